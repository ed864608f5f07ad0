#include "quadsmc/integration/explicit_rk.hpp"

#include "quadsmc/common/enum_names.hpp"

namespace quadsmc {

std::string_view IntegratorName(IntegratorKind kind) { return EnumName(kind); }

}  // namespace quadsmc
