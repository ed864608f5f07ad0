#include "quadsmc/control/open_loop.hpp"

#include "quadsmc/common/validation.hpp"

namespace quadsmc {

void OpenLoopConfig::Validate() const {
  const std::string p = name.empty() ? std::string("open-loop") : name;
  RequireNonNegative(p + ".thrust_to_weight", thrust_to_weight);
}

}  // namespace quadsmc
