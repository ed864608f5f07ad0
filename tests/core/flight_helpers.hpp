#pragma once
// Flights of one controller on the paper's plant (ClosedLoop<EulerRateModel, Controller>), for
// the tests of controllers that are not (yet) in the registry.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/simulation/closed_loop.hpp"

namespace quadsmc::testing {

inline const char* TimingName(ControllerTiming t) {
  return t == ControllerTiming::kSampled ? "sampled" : "continuous";
}

/// One flight of the paper's plant (cfg.plant) with the controller built on cfg.nominal.
template <class Controller>
RunResult FlyPaperPlant(const SimulationConfig& cfg, const typename Controller::Config& c = {}) {
  cfg.Validate();
  c.Validate();
  ClosedLoop<EulerRateModel, Controller> loop(
      cfg, EulerRateModel(cfg.plant, cfg.model),
      Controller(c, cfg.nominal, cfg.model.yaw_input_coefficient), c.name);
  loop.Reset();
  return loop.Finish();
}

/// max |e_x|, |e_y|, |e_z| over the logged instants with t >= from.
inline double WorstPositionError(const RunResult& r, double from) {
  double worst = 0.0;
  for (const LogRow& row : r.log)
    if (row.t >= from)
      for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(row.error[i]));
  return worst;
}

/// Hover at (0, 0, 1) m from that point at rest, without disturbance.
inline SimulationConfig HoverExperiment(ControllerTiming timing, double duration) {
  SimulationConfig cfg;
  cfg.reference = HoverReference{};
  cfg.disturbance = {};
  cfg.initial.position = Vec3(0, 0, 1);
  cfg.duration = duration;
  cfg.timing = timing;
  return cfg;
}

/// Started on the hover point at rest, with the nominal model exact, every error of a 5 s
/// flight stays below `tol` under both timings: the law demands exactly the hover thrust.
template <class Controller>
void ExpectHoverIsAnEquilibrium(double tol) {
  for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
    const RunResult r = FlyPaperPlant<Controller>(HoverExperiment(timing, 5.0));
    ASSERT_TRUE(r.completed()) << TimingName(timing) << ": " << r.Describe();
    double worst = 0.0;
    for (const LogRow& row : r.log)
      for (double e : row.error) worst = std::max(worst, std::abs(e));
    EXPECT_LT(worst, tol) << TimingName(timing);
  }
}

/// The helix of radius 1 m at 0.5 rad/s climbing 0.2 m/s about (0, 0, 1) m, from the origin,
/// without disturbance.
inline SimulationConfig HelixExperiment(double duration) {
  SimulationConfig cfg;
  HelixReference helix;
  helix.climb_rate = 0.2;
  cfg.reference = helix;
  cfg.disturbance = {};
  cfg.duration = duration;
  return cfg;
}

/// Flies `cfg` under both timings: each flight completes, and its position error stays below
/// `bound` [m] from `from` [s] on (the worst is printed, labelled `what`).
template <class Controller>
void ExpectTracksUnderBothTimings(SimulationConfig cfg, double from, double bound,
                                  const char* what) {
  for (ControllerTiming timing : {ControllerTiming::kSampled, ControllerTiming::kContinuous}) {
    cfg.timing = timing;
    const RunResult r = FlyPaperPlant<Controller>(cfg);
    ASSERT_TRUE(r.completed()) << what << " " << TimingName(timing) << ": " << r.Describe();
    const double worst = WorstPositionError(r, from);
    std::printf("  %s, %s: worst |e| from %g s = %.3g m\n", what, TimingName(timing), from, worst);
    EXPECT_LT(worst, bound) << what << " " << TimingName(timing);
  }
}

}  // namespace quadsmc::testing
