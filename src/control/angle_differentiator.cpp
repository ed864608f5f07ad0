#include "quadsmc/control/angle_differentiator.hpp"

namespace quadsmc {

namespace {
struct FilterState {
  double y, ydot;
};
// Critically damped filter y'' = wn^2 (u - y) - 2 wn y', advanced by forward Euler over dt with
// the input held at u (zero-order hold between major steps).
FilterState AdvanceFilter(double y, double ydot, double u, double wn, double dt) {
  const double ydd = wn * wn * (u - y) - 2.0 * wn * ydot;
  return {y + dt * ydot, ydot + dt * ydd};
}
}  // namespace

DerivativeEstimate AngleDifferentiator::Estimate(double u, double t) const {
  if (!primed_) return {};  // Simulink Derivative block: initial output 0 (docs/model.md §6 item 8)
  switch (method_) {
    case DesiredAngleDerivative::kZero:
      return {};
    case DesiredAngleDerivative::kBackwardDifference: {
      // du/dt = (u - u_last_major) / (t - t_last_major), cascaded for the second derivative.
      const double dt = t - t_mem_;
      if (!(dt > 0.0)) return {d1_mem_, 0.0};
      const double d1 = (u - u_mem_) / dt;
      return {d1, (d1 - d1_mem_) / dt};
    }
    case DesiredAngleDerivative::kCommandFilter: {
      const FilterState s = AdvanceFilter(y_, ydot_, u_mem_, wn_, t - t_mem_);
      return {s.ydot, wn_ * wn_ * (u - s.y) - 2.0 * wn_ * s.ydot};
    }
  }
  return {};
}

void AngleDifferentiator::Commit(double u, double t, const DerivativeEstimate& e) {
  if (method_ == DesiredAngleDerivative::kCommandFilter) {
    if (!primed_) {
      y_ = u;  // start at rest on the command: no start-up transient
      ydot_ = 0.0;
    } else {
      const FilterState s = AdvanceFilter(y_, ydot_, u_mem_, wn_, t - t_mem_);
      y_ = s.y;
      ydot_ = s.ydot;
    }
  }
  primed_ = true;
  u_mem_ = u;
  d1_mem_ = e.first;
  t_mem_ = t;
}

}  // namespace quadsmc
