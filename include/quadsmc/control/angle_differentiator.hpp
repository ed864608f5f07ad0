#pragma once
/// @file First and second derivatives of the desired angles (docs/model.md §6 item 8, §13 item 13).

#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

/// Derivative estimate of one signal: first and second derivative, for scalar T.
template <class T>
struct DerivativeEstimateT {
  T first = T(0.0);
  T second = T(0.0);
};
using DerivativeEstimate = DerivativeEstimateT<double>;

/// Differentiates one desired angle by the selected method, for scalar T (double, or a SIMD
/// batch: one signal per lane, all committed at the same instants). The estimate at time t uses
/// the memory of the last committed major step and does not change it; Commit advances the
/// memory. That split serves both controller timings: sampled (evaluate, commit, every Ts) and
/// continuous-in-loop (evaluate at every stage, commit at major steps), as the Simulink
/// Derivative block does: du/dt = (u - u_last_major) / (t - t_last_major), initial output 0.
template <class T>
class AngleDifferentiatorT {
 public:
  using Estimate_ = DerivativeEstimateT<T>;

  AngleDifferentiatorT() = default;
  AngleDifferentiatorT(DesiredAngleDerivative method, double natural_frequency)
      : method_(method), wn_(natural_frequency) {}

  void Reset() {
    primed_ = false;
    t_mem_ = 0.0;
    u_mem_ = d1_mem_ = y_ = ydot_ = T(0.0);
  }

  /// The estimate for input u at time t >= the last committed time.
  Estimate_ Estimate(const T& u, double t) const {
    if (!primed_) return {};  // Simulink Derivative block: initial output 0 (docs/model.md §6)
    switch (method_) {
      case DesiredAngleDerivative::kZero:
        return {};
      case DesiredAngleDerivative::kBackwardDifference: {
        // du/dt = (u - u_last_major) / (t - t_last_major), cascaded for the second derivative.
        const double dt = t - t_mem_;
        if (!(dt > 0.0)) return {d1_mem_, T(0.0)};
        const T d1 = (u - u_mem_) / dt;
        return {d1, (d1 - d1_mem_) / dt};
      }
      case DesiredAngleDerivative::kCommandFilter: {
        T y, ydot;
        AdvanceFilter(y_, ydot_, u_mem_, t - t_mem_, y, ydot);
        return {ydot, wn_ * wn_ * (u - y) - 2.0 * wn_ * ydot};
      }
    }
    return {};
  }

  /// Records input u and its estimate as the memory of the major step at time t.
  void Commit(const T& u, double t, const Estimate_& e) {
    if (method_ == DesiredAngleDerivative::kCommandFilter) {
      if (!primed_) {
        y_ = u;  // start at rest on the command: no start-up transient
        ydot_ = T(0.0);
      } else {
        T y, ydot;
        AdvanceFilter(y_, ydot_, u_mem_, t - t_mem_, y, ydot);
        y_ = y;
        ydot_ = ydot;
      }
    }
    primed_ = true;
    u_mem_ = u;
    d1_mem_ = e.first;
    t_mem_ = t;
  }

 private:
  // Critically damped filter y'' = wn^2 (u - y) - 2 wn y', advanced by forward Euler over dt
  // with the input held at u (zero-order hold between major steps).
  void AdvanceFilter(const T& y, const T& ydot, const T& u, double dt, T& y_next,
                     T& ydot_next) const {
    const T ydd = wn_ * wn_ * (u - y) - 2.0 * wn_ * ydot;
    y_next = y + dt * ydot;
    ydot_next = ydot + dt * ydd;
  }

  DesiredAngleDerivative method_ = DesiredAngleDerivative::kBackwardDifference;
  double wn_ = 50.0;
  bool primed_ = false;
  double t_mem_ = 0.0;
  T u_mem_ = T(0.0), d1_mem_ = T(0.0);  // backward-difference memories
  T y_ = T(0.0), ydot_ = T(0.0);        // command-filter states
};
using AngleDifferentiator = AngleDifferentiatorT<double>;

}  // namespace quadsmc
