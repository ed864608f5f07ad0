#pragma once
// Inputs shared by the benchmarks: states and references visited by a real paper flight, so the
// kernels see the branch and value patterns of the step loop rather than one repeated point.

#include <vector>

#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::bench {

/// Rows of one ASOSMC paper flight (60 s, every 10th step: 1201 distinct instants).
inline const std::vector<LogRow>& PaperFlightRows() {
  static const std::vector<LogRow> rows = [] {
    SimulationConfig cfg;
    cfg.log_every = 10;
    return Simulate(cfg, AsosmcTable2()).log;
  }();
  return rows;
}

/// The quantities of a logged instant.
inline InitialCondition QuantitiesOf(const LogRow& r) {
  InitialCondition c;
  for (int i = 0; i < 3; ++i) {
    c.position[i] = r.position[static_cast<std::size_t>(i)];
    c.velocity[i] = r.velocity[static_cast<std::size_t>(i)];
    c.euler[i] = r.euler[static_cast<std::size_t>(i)];
    c.euler_rates[i] = r.euler_rates[static_cast<std::size_t>(i)];
  }
  return c;
}

/// What a controller measures at a logged instant.
inline VehicleMeasurement MeasurementOf(const LogRow& r) {
  return VehicleMeasurement::Of(QuantitiesOf(r));
}

using State = EulerRateModel::State;

/// The model states of PaperFlightRows.
inline std::vector<State> FlightStates() {
  std::vector<State> xs;
  const EulerRateModel model(PaperTable1Parameters(), ModelOptions{});
  for (const LogRow& r : PaperFlightRows()) xs.push_back(model.StateFrom(QuantitiesOf(r)));
  return xs;
}

/// 0: CSMC, 1: SOSMC, 2: ASOSMC (Table 2 presets).
inline ControllerConfig LawConfig(int law) {
  switch (law) {
    case 0:
      return CsmcTable2();
    case 1:
      return SosmcTable2();
    default:
      return AsosmcTable2();
  }
}

}  // namespace quadsmc::bench
