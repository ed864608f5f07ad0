#pragma once
/// @file First and second derivatives of the desired angles (docs/model.md §6 item 8, §13 item 13).

#include "quadsmc/control/controller_config.hpp"

namespace quadsmc {

/// Derivative estimate of one signal: first and second derivative.
struct DerivativeEstimate {
  double first = 0.0;
  double second = 0.0;
};

/// Differentiates one desired angle by the selected method. The estimate at time t uses the
/// memory of the last committed major step and does not change it; Commit advances the memory.
/// That split serves both controller timings: sampled (evaluate, commit, every Ts) and
/// continuous-in-loop (evaluate at every stage, commit at major steps), as the Simulink
/// Derivative block does: du/dt = (u - u_last_major) / (t - t_last_major), initial output 0.
class AngleDifferentiator {
 public:
  AngleDifferentiator() = default;
  AngleDifferentiator(DesiredAngleDerivative method, double natural_frequency)
      : method_(method), wn_(natural_frequency) {}

  void Reset() {
    primed_ = false;
    u_mem_ = d1_mem_ = t_mem_ = y_ = ydot_ = 0.0;
  }

  /// The estimate for input u at time t >= the last committed time.
  DerivativeEstimate Estimate(double u, double t) const;
  /// Records input u and its estimate as the memory of the major step at time t.
  void Commit(double u, double t, const DerivativeEstimate& estimate);

 private:
  DesiredAngleDerivative method_ = DesiredAngleDerivative::kBackwardDifference;
  double wn_ = 50.0;
  bool primed_ = false;
  double u_mem_ = 0.0, d1_mem_ = 0.0, t_mem_ = 0.0;  // backward-difference memories
  double y_ = 0.0, ydot_ = 0.0;                      // command-filter states
};

}  // namespace quadsmc
