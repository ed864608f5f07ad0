// What the realistic plant costs against the paper's: one 60 s flight on
//   case 0  the paper's Euler-rate model (Table 1 vehicle, the default SimulationConfig),
//   case 1  the quaternion rigid body with ideal rotors and no wind (same vehicle),
//   case 2  the rigid body with the Mambo's first-order, speed-limited rotors and Dryden wind
//           (2 m/s mean along x, altitude 2 m, W20 = 3 m/s), the Mambo as plant and nominal
//           vehicle with the paper's drag so that the wind has something to act on (the
//           dryden-wind rung of scenarios/realism-ladder without its sensors),
//   case 3  the Euler-rate model with that wind and the ladder's sensor noise: the cost of the
//           wind field and the sensors without the rigid body.
// The target: case 2 costs at most twice case 0. ASOSMC leaves the attitude bound at 1.5 s on the
// Mambo's paper trajectory, so every case flies one of two flights that complete on all four
// plants: flight 0, ASOSMC holding (0, 0, 1) with the paper disturbance from 30 s; flight 1, the
// PID cascade on the paper trajectory. A flight that ends early is reported as an error, not
// timed. One iteration = one flight, from building the Simulation to the RunResult with its
// metrics, with the log kept (as the CLI does) and without.
#include <benchmark/benchmark.h>

#include <string>

#include "quadsmc/model/rotor_config.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::bench {
namespace {

SimulationConfig RealismCase(int c) {
  SimulationConfig cfg;  // every default is the paper scenario
  if (c == 1) cfg.plant_model = "rigid-body";
  if (c == 2) {
    cfg.plant_model = "rigid-body";
    cfg.plant = *VehicleParametersPreset("mambo");
    cfg.plant.drag = PaperTable1Parameters().drag;
    cfg.nominal = cfg.plant;
    cfg.rotors = RotorPresetOf("mambo");
  }
  if (c >= 2) {
    cfg.wind.model = WindModel::kDryden;
    cfg.wind.mean = Vec3(2.0, 0.0, 0.0);
    cfg.wind.altitude = 2.0;
    cfg.wind.wind_at_6m = 3.0;
  }
  if (c == 3) {  // the realism ladder's sensor rung
    cfg.sensors.position_noise = 0.005;
    cfg.sensors.velocity_noise = 0.01;
    cfg.sensors.attitude_noise = 0.002;
    cfg.sensors.rate_noise = 0.005;
    cfg.sensors.gyro_bias_walk = 0.0005;
  }
  return cfg;
}

const char* const kCaseNames[] = {"paper-model", "rigid-body", "rigid-body+rotors+wind",
                                  "paper-model+wind+sensors"};

void BM_RealismFlight(benchmark::State& st) {
  SimulationConfig cfg = RealismCase(static_cast<int>(st.range(1)));
  AnyControllerConfig controller = *ControllerPreset("asosmc");
  if (st.range(0) == 0) {
    cfg.reference = HoverReference{};
  } else {
    controller = PidConfig{};
  }
  cfg.keep_log = st.range(2) != 0;
  st.SetLabel(std::string(st.range(0) == 0 ? "asosmc hover, " : "pid paper, ") +
              kCaseNames[st.range(1)] + (cfg.keep_log ? ", log" : ", no-log"));
  std::size_t steps = 0;
  for (auto _ : st) {
    Simulation sim(cfg, controller);
    RunResult r = sim.Run();
    if (!r.completed()) {
      st.SkipWithError(("the flight ends early: " + r.Describe()).c_str());
      break;
    }
    steps += r.steps;
    benchmark::DoNotOptimize(r.metrics.windows.data());
  }
  st.SetItemsProcessed(st.iterations());  // flights per second
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RealismFlight)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}, {1, 0}})
    ->ArgNames({"flight", "case", "log"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsmc::bench
