#include "quadsmc/simulation/lanes.hpp"

#include <stdexcept>
#include <variant>

#include "quadsmc/model/euler_rate_model.hpp"

namespace quadsmc {

namespace lanes {
// One per instruction set (lanes_sse2.cpp, lanes_avx.cpp): `lanes` is 2, 4 or 8, and the
// experiments are that many valid, eligible, matching ones.
std::vector<RunResult> FlySse2(int lanes, const SimulationConfig* experiments,
                               const ControllerConfig& controller);
std::vector<RunResult> FlyAvx(int lanes, const SimulationConfig* experiments,
                              const ControllerConfig& controller);
}  // namespace lanes

std::string_view LaneKernelName(LaneKernel kernel) {
  return kernel == LaneKernel::kAvx ? "avx" : "sse2";
}

bool LaneKernelRuns(LaneKernel kernel) {
  if (kernel == LaneKernel::kSse2) return true;
#if defined(QUADSMC_NO_AVX_KERNEL)
  return false;  // built without it (QUADSMC_AVX_KERNEL=OFF)
#else
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx");
#endif
}

LaneKernel FastestLaneKernel() {
  return LaneKernelRuns(LaneKernel::kAvx) ? LaneKernel::kAvx : LaneKernel::kSse2;
}

int AutoLanes() { return FastestLaneKernel() == LaneKernel::kAvx ? 4 : 2; }

bool IsLaneCount(int lanes) {
  for (int n : kLaneCounts)
    if (n == lanes) return true;
  return false;
}

std::string LaneIneligibility(const SimulationConfig& config,
                              const AnyControllerConfig& controller) {
  if (config.plant_model != EulerRateModel::kName)
    return "plant.model is \"" + config.plant_model + "\" (lanes fly \"euler-rate\")";
  if (!std::holds_alternative<ControllerConfig>(controller))
    return "controller " + ControllerName(controller) + " is not of kind \"smc\"";
  if (config.timing != ControllerTiming::kSampled) return "simulation.timing is not \"sampled\"";
  if (config.wind.model != WindModel::kNone) return "wind is on";
  if (config.sensors.enabled()) return "sensor effects are on";
  return {};
}

std::string LaneMismatch(const SimulationConfig& a, const SimulationConfig& b) {
  if (a.integrator != b.integrator) return "simulation.integrator differs";
  if (a.step != b.step || a.duration != b.duration || a.control_period != b.control_period ||
      a.timing != b.timing)
    return "the step, duration, control period or timing differs";
  if (!(a.reference == b.reference)) return "the reference differs";
  if (!(a.nominal == b.nominal)) return "the controller's vehicle ([vehicle]) differs";
  if (a.model.yaw_input_coefficient != b.model.yaw_input_coefficient)
    return "the controller's yaw input coefficient differs";
  if (!(a.metrics == b.metrics) || !(a.EffectiveMetricWindows() == b.EffectiveMetricWindows()) ||
      !(a.EffectiveStepSpec() == b.EffectiveStepSpec()))
    return "the metrics differ";
  if (!DisturbanceEvaluator::Compatible(a.disturbance, b.disturbance))
    return "the disturbance's components differ in more than amplitude, phase and scale";
  return {};
}

std::vector<RunResult> FlyInLanes(std::span<const SimulationConfig> experiments,
                                  const ControllerConfig& controller, int lanes,
                                  LaneKernel kernel) {
  if (!IsLaneCount(lanes))
    throw std::invalid_argument("FlyInLanes: lanes must be 2, 4 or 8, not " +
                                std::to_string(lanes));
  if (!LaneKernelRuns(kernel))
    throw std::invalid_argument("FlyInLanes: this CPU does not run the " +
                                std::string(LaneKernelName(kernel)) + " kernel");
  controller.Validate();
  for (const SimulationConfig& e : experiments) {
    e.Validate();
    std::string why = LaneIneligibility(e, controller);
    if (why.empty()) why = LaneMismatch(experiments.front(), e);
    if (!why.empty()) throw std::invalid_argument("FlyInLanes: " + why);
  }
  std::vector<RunResult> out;
  out.reserve(experiments.size());
  std::vector<SimulationConfig> batch;
  for (std::size_t first = 0; first < experiments.size(); first += lanes) {
    batch.assign(experiments.begin() + static_cast<std::ptrdiff_t>(first),
                 experiments.begin() +
                     static_cast<std::ptrdiff_t>(std::min(first + lanes, experiments.size())));
    const std::size_t real = batch.size();
    while (batch.size() < static_cast<std::size_t>(lanes)) batch.push_back(batch.front());
#if defined(QUADSMC_NO_AVX_KERNEL)
    std::vector<RunResult> r = lanes::FlySse2(lanes, batch.data(), controller);
#else
    std::vector<RunResult> r = kernel == LaneKernel::kAvx
                                   ? lanes::FlyAvx(lanes, batch.data(), controller)
                                   : lanes::FlySse2(lanes, batch.data(), controller);
#endif
    for (std::size_t i = 0; i < real; ++i) out.push_back(std::move(r[i]));
  }
  return out;
}

}  // namespace quadsmc
