#pragma once
/// @file Adaptive Dormand-Prince RK5(4) with error control, for reference runs of smooth problems.
///
///     0   |
///    1/5  | 1/5
///   3/10  | 3/40        9/40
///    4/5  | 44/45      -56/15       32/9
///    8/9  | 19372/6561 -25360/2187  64448/6561 -212/729
///     1   | 9017/3168  -355/33      46732/5247  49/176   -5103/18656
///     1   | 35/384      0           500/1113    125/192  -2187/6784    11/84
///   ------+--------------------------------------------------------------------------
///   5th   | 35/384      0           500/1113    125/192  -2187/6784    11/84      0
///   4th   | 5179/57600  0           7571/16695  393/640  -92097/339200 187/2100   1/40
/// Local extrapolation (the 5th-order solution is kept), FSAL, the standard PI-free controller
/// h_new = h * clamp(0.9 * err^{-1/5}, 0.2, 5) with the mixed error norm of Hairer et al.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

struct DormandPrinceOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;
  double initial_step = 1e-3;
  double min_step = 1e-12;
  double max_step = std::numeric_limits<double>::infinity();
  long max_steps = 10'000'000;
};

struct DormandPrinceResult {
  bool success = false;
  long accepted_steps = 0;
  long rejected_steps = 0;
  double last_step = 0.0;
  double reached_time = 0.0;
};

/// Integrates x from t0 to t1 (> t0). f(t, x, xdot). State is a fixed-size Eigen vector.
template <class State, class F>
DormandPrinceResult IntegrateDormandPrince(F& f, double t0, double t1, State& x,
                                           const DormandPrinceOptions& o = {}) {
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // e_i = b_i (5th) - bhat_i (4th).
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;

  DormandPrinceResult r;
  double t = t0;
  double h = std::min(o.initial_step, t1 - t0);
  State k1, k2, k3, k4, k5, k6, k7, y, err;
  f(t, x, k1);
  while (t < t1) {
    if (r.accepted_steps + r.rejected_steps >= o.max_steps) break;
    const bool last = t + h >= t1;
    if (last) h = t1 - t;
    y = x + h * a21 * k1;
    f(t + c2 * h, y, k2);
    y = x + h * (a31 * k1 + a32 * k2);
    f(t + c3 * h, y, k3);
    y = x + h * (a41 * k1 + a42 * k2 + a43 * k3);
    f(t + c4 * h, y, k4);
    y = x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
    f(t + c5 * h, y, k5);
    y = x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
    f(t + h, y, k6);
    y = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    f(t + h, y, k7);
    err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double norm = 0.0;
    for (int i = 0; i < x.size(); ++i) {
      const double sc =
          o.absolute_tolerance + o.relative_tolerance * std::max(std::abs(x[i]), std::abs(y[i]));
      norm += (err[i] / sc) * (err[i] / sc);
    }
    norm = math::Sqrt(norm / static_cast<double>(x.size()));
    if (!std::isfinite(norm)) break;
    const double factor = std::clamp(0.9 * math::Pow(std::max(norm, 1e-10), -0.2), 0.2, 5.0);
    if (norm <= 1.0) {
      t = last ? t1 : t + h;
      x = y;
      k1 = k7;
      ++r.accepted_steps;
      r.last_step = h;
      h = std::min(h * factor, o.max_step);
    } else {
      ++r.rejected_steps;
      h *= std::max(factor, 0.2);
      if (h < o.min_step) break;
    }
  }
  r.reached_time = t;
  r.success = t >= t1;
  return r;
}

}  // namespace quadsmc
