#pragma once
/// @file Flights in SIMD lanes: several experiments that share their structure flown in lockstep,
/// one per lane, each bit-identical to the same experiment flown alone (docs/performance.md,
/// "Flights in lanes").
///
/// What may differ between the lanes of one batch: the simulated vehicle ([plant]), the initial
/// state, the disturbance's amplitudes, phases and scale, and the divergence limits. Everything
/// else (the controller's configuration and nominal vehicle, the reference, the solver, the
/// timing, the metric windows) is the first flight's. A lane that diverges is masked from then
/// on and reported with its own time and reason.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "quadsmc/simulation/simulation_config.hpp"

namespace quadsmc {

/// The instruction set a batch is flown with. Every kernel gives the same bits (the math
/// layer's SLEEF functions are the same on each); they differ only in speed.
enum class LaneKernel {
  kSse2,  ///< 2 doubles an instruction (every x86-64 CPU)
  kAvx,   ///< 4 doubles an instruction
};
std::string_view LaneKernelName(LaneKernel kernel);

/// Whether this CPU runs the kernel.
bool LaneKernelRuns(LaneKernel kernel);
/// The fastest kernel this CPU runs.
LaneKernel FastestLaneKernel();
/// The widest lanes worth flying on this CPU: the fastest kernel's native width (4 with AVX,
/// else 2).
int AutoLanes();
/// The lane counts a batch may have.
inline constexpr int kLaneCounts[] = {2, 4, 8};
bool IsLaneCount(int lanes);

/// Why the pair cannot fly in lanes at all (empty when it can): lanes fly the paper's
/// Euler-rate plant with the sliding-mode cascade, in sampled timing, without wind or sensor
/// effects. Anything else flies alone.
std::string LaneIneligibility(const SimulationConfig& config,
                              const AnyControllerConfig& controller);

/// Why `other` cannot share a batch with `first` (empty when it can): the solver, timing, step
/// count, reference, metrics and the disturbance's structure must be the same.
std::string LaneMismatch(const SimulationConfig& first, const SimulationConfig& other);

/// Flies the experiments with one controller, `lanes` at a time (2, 4 or 8; a last batch that
/// is not full is padded and the padding dropped), and returns one result per experiment, in
/// order: the same results, bit for bit, as Simulate on each alone. Every experiment must be
/// valid, eligible and match the first (LaneIneligibility, LaneMismatch: std::invalid_argument
/// otherwise). No log is kept (keep_log is ignored): metrics only, as a sweep flies.
std::vector<RunResult> FlyInLanes(std::span<const SimulationConfig> experiments,
                                  const ControllerConfig& controller, int lanes,
                                  LaneKernel kernel = FastestLaneKernel());

}  // namespace quadsmc
