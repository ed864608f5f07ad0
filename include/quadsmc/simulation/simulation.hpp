#pragma once
/// @file The closed-loop simulator behind one non-template interface, for the CLI, sweeps and
/// embedding (docs/model.md §11, §14; the template itself: closed_loop.hpp).

#include <memory>
#include <span>

#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "quadsmc/simulation/simulation_config.hpp"

namespace quadsmc {

/// One controller of any registered kind flying one experiment, with the plant model the
/// experiment names. The pair
/// is chosen once, at construction (one virtual call per Step or Run, none inside the step
/// loop). Prepare (or Reset) allocates everything; Step and Execute run without a heap
/// allocation (tested); Finish computes the metrics.
class Simulation {
 public:
  /// Throws std::invalid_argument for a plant model the registry does not know.
  Simulation(SimulationConfig config, const AnyControllerConfig& controller);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Reset to the configured initial condition.
  void Prepare();
  /// Back to t = 0 at `initial`: the same flight as a fresh Simulation's, bit for bit.
  void Reset(const InitialCondition& initial);
  /// One control period (Ts sampled, h continuous); false once the flight has ended.
  bool Step();
  /// Flies to the end (or to the divergence).
  void Execute();
  /// The result with its metrics (flies to the end first if needed).
  RunResult Finish();
  /// Prepare, Execute, Finish.
  RunResult Run();

  bool finished() const;
  double time() const;                     ///< t of the last recorded instant [s]
  const LogRow& last_row() const;          ///< the last recorded instant
  VehicleMeasurement measurement() const;  ///< what the controller saw at time()
  std::span<const double> state() const;   ///< the plant's state at time() (plant's layout)
  const LogLayout& layout() const;         ///< the log's columns

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Convenience: validate both configs and run.
RunResult Simulate(const SimulationConfig& config, const AnyControllerConfig& controller);

}  // namespace quadsmc
