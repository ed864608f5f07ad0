// The lane kernel for SSE2 (every x86-64 CPU): math::Batch<N> as N/2 SSE2 vectors.
#include "lane_loop.hpp"

namespace quadsmc::lanes {

std::vector<RunResult> FlySse2(int lanes, const SimulationConfig* experiments,
                               const ControllerConfig& controller) {
  return FlyBatch(lanes, experiments, controller);
}

}  // namespace quadsmc::lanes
