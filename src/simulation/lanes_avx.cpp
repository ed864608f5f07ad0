// The lane kernel for AVX (built with -mavx, without FMA: src/CMakeLists.txt): math::Batch<N> as
// N/4 AVX vectors (a Batch<2> is half of one). Called only where the CPU has AVX (lanes.cpp).
#include "lane_loop.hpp"

namespace quadsmc::lanes {

std::vector<RunResult> FlyAvx(int lanes, const SimulationConfig* experiments,
                              const ControllerConfig& controller) {
  return FlyBatch(lanes, experiments, controller);
}

}  // namespace quadsmc::lanes
