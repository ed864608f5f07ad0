// Dryden turbulence sampled exactly at the step (docs/realism.md).
//
// The u filter is first order: its samples are an Ornstein-Uhlenbeck process, x+ = a x +
// sqrt(1 - a^2) eta with a = exp(-V h / L_u), in units of sigma_u.
//
// The v and w filters are (1 + sqrt(3) T s) / (1 + T s)^2, T = L / V, written as the cascade
// x1' = -x1/T + w, x2' = (x1 - x2)/T with output proportional to sqrt(3) x1 + (1 - sqrt(3)) x2
// (partial fractions of the filter). A = (-I + N) / T with N nilpotent, so
// exp(A h) = exp(-r) [[1, 0], [r, 1]], r = h / T. In coordinates z scaled so that the stationary
// covariance (the solution of A P + P A^T + B B^T = 0) is P = [[2, 1], [1, 1]], the exact
// discrete noise covariance, Van Loan's integral of e^{As} B B^T e^{A^T s} over [0, h], equals
// P - Ad P Ad^T = [[2 f0(2r), f1(2r)], [f1(2r), f2(2r)]] with f_n(x) = 1 - e^{-x} sum_{k<=n}
// x^k/k!. The output c z with c = (sigma / 2) (sqrt(3), 1 - sqrt(3)) has variance c P c^T =
// sigma^2. Since Qd is P - Ad P Ad^T exactly and the state starts from a draw of N(0, P), every
// sample has covariance P: the sampled standard deviation is sigma at every step size.
#include "quadsmc/environment/wind.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "quadsmc/common/random.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {
namespace {

constexpr double kFeet = 0.3048;  // [m/ft]

/// f_n(x) = 1 - e^{-x} sum_{k=0}^{n} x^k / k! = e^{-x} sum_{k>n} x^k / k! for x >= 0, the
/// regularised lower incomplete gamma P(n + 1, x). Below x = 2 the tail series is summed, since
/// 1 - e^{-x}(...) loses all digits as x -> 0 (f_2 ~ x^3 / 6) and the Cholesky factor of Qd
/// needs them (its determinant ~ x^4 / 12).
double IncompleteGammaTail(int n, double x) {
  if (x >= 2.0) {
    double term = 1.0, partial = 1.0;
    for (int k = 1; k <= n; ++k) {
      term *= x / k;
      partial += term;
    }
    return -math::Expm1(-x) - (partial - 1.0) * math::Exp(-x);
  }
  double term = 1.0;
  for (int k = 1; k <= n + 1; ++k) term *= x / k;
  double sum = 0.0;
  for (int k = n + 2; term > 1e-18 * sum && k < 200; ++k) {
    sum += term;
    term *= x / k;
  }
  return math::Exp(-x) * sum;
}

void RequireNanOr(std::string_view field, double v, bool positive) {
  if (std::isnan(v)) return;
  if (positive) {
    if (!std::isfinite(v) || !(v > 0))
      throw ValidationError(std::string(field), FormatDouble(v), "nan (from altitude) or > 0");
  } else if (!std::isfinite(v) || !(v >= 0)) {
    throw ValidationError(std::string(field), FormatDouble(v),
                          "nan (from altitude and wind_at_6m) or >= 0");
  }
}

}  // namespace

void WindConfig::Validate(std::string_view prefix) const {
  const std::string p = std::string(prefix) + ".";
  if (model != WindModel::kNone && model != WindModel::kConstant && model != WindModel::kDryden)
    throw ValidationError(p + "model", std::to_string(static_cast<int>(model)),
                          "one of none, constant, dryden");
  static constexpr const char* kXyz[3] = {"x", "y", "z"};
  static constexpr const char* kUvw[3] = {"u", "v", "w"};
  for (int i = 0; i < 3; ++i) RequireFinite(p + "mean." + kXyz[i], mean[i]);
  RequireClosedInterval(p + "altitude", altitude, kWindMinAltitude, kWindMaxAltitude);
  RequireNonNegative(p + "wind_at_6m", wind_at_6m);
  for (int i = 0; i < 3; ++i) {
    RequireNanOr(p + "sigma." + kUvw[i], sigma[i], false);
    RequireNanOr(p + "length_scale." + kUvw[i], length_scale[i], true);
  }
  if (!std::isnan(airspeed)) {
    if (!std::isfinite(airspeed) || !(airspeed > 0))
      throw ValidationError(p + "airspeed", FormatDouble(airspeed), "nan (|mean|) or > 0");
  } else if (model == WindModel::kDryden && !(mean.norm() > 0)) {
    throw ValidationError(p + "airspeed", "(not given)",
                          "given, > 0, when the mean wind is zero (dryden needs a "
                          "frozen-turbulence speed)");
  }
}

DrydenParameters DrydenParametersOf(const WindConfig& c) {
  const double h_ft = c.altitude / kFeet;
  const double base = 0.177 + 0.000823 * h_ft;
  const double length_uv = h_ft / math::Pow(base, 1.2) * kFeet;
  const double sigma_w = 0.1 * c.wind_at_6m;
  const double sigma_uv = sigma_w / math::Pow(base, 0.4);
  const Vec3 rule_sigma(sigma_uv, sigma_uv, sigma_w);
  const Vec3 rule_length(length_uv, length_uv, c.altitude);
  DrydenParameters d{};
  for (int i = 0; i < 3; ++i) {
    d.sigma[i] = std::isnan(c.sigma[i]) ? rule_sigma[i] : c.sigma[i];
    d.length[i] = std::isnan(c.length_scale[i]) ? rule_length[i] : c.length_scale[i];
  }
  const double speed = c.mean.norm();
  d.airspeed = !std::isnan(c.airspeed) ? c.airspeed
               : speed > 0             ? speed
                                       : std::numeric_limits<double>::quiet_NaN();
  return d;
}

WindField::WindField(const WindConfig& config, double step)
    : model_(config.model), seed_(config.seed), mean_(config.mean) {
  config.Validate();
  RequirePositive("step", step);
  parameters_ = DrydenParametersOf(config);
  if (model_ != WindModel::kDryden) return;

  const Vec3 horizontal(mean_[0], mean_[1], 0.0);
  if (horizontal.norm() > 0) u_dir_ = horizontal / horizontal.norm();
  v_dir_ = Vec3(-u_dir_[1], u_dir_[0], 0.0);

  const double speed = parameters_.airspeed;
  const double r_u = speed * step / parameters_.length[0];
  a_u_ = math::Exp(-r_u);
  b_u_ = math::Sqrt(-math::Expm1(-2.0 * r_u));
  u_on_ = parameters_.sigma[0] > 0;
  stream_u_ = StreamOfName("wind.u");

  const double sqrt3 = math::Sqrt(3.0);
  auto build = [&](SecondOrderAxis& axis, int i, std::string_view name) {
    const double r = speed * step / parameters_.length[i];
    const double e = math::Exp(-r);
    axis.ad << e, 0.0, r * e, e;
    const double f0 = IncompleteGammaTail(0, 2.0 * r);
    const double f1 = IncompleteGammaTail(1, 2.0 * r);
    const double f2 = IncompleteGammaTail(2, 2.0 * r);
    const double l11 = math::Sqrt(2.0 * f0);
    const double l21 = f1 / l11;
    // f2 - l21^2 = (2 f0 f2 - f1^2) / (2 f0): the determinant form keeps its digits.
    const double l22 = math::Sqrt(std::max(0.0, (2.0 * f0 * f2 - f1 * f1) / (2.0 * f0)));
    axis.lq << l11, 0.0, l21, l22;
    axis.c << 0.5 * parameters_.sigma[i] * sqrt3, 0.5 * parameters_.sigma[i] * (1.0 - sqrt3);
    axis.on = parameters_.sigma[i] > 0;
    axis.stream0 = StreamOfName(std::string("wind.") + std::string(name) + ".0");
    axis.stream1 = StreamOfName(std::string("wind.") + std::string(name) + ".1");
  };
  build(v_, 1, "v");
  build(w_, 2, "w");
}

void WindField::Reset() { k_ = 0; }

Vec3 WindField::Next() {
  const std::uint64_t k = k_++;
  if (model_ == WindModel::kNone) return Vec3::Zero();
  if (model_ == WindModel::kConstant) return mean_;

  Vec3 wind = mean_;
  if (u_on_) {
    const double eta = NormalFromCounter(seed_, stream_u_, k);
    // Sample 0 is a draw of the stationary distribution N(0, 1): no warm-up transient.
    x_u_ = k == 0 ? eta : a_u_ * x_u_ + b_u_ * eta;
    wind += (parameters_.sigma[0] * x_u_) * u_dir_;
  }
  auto step = [&](SecondOrderAxis& axis) {
    const Eigen::Vector2d eta(NormalFromCounter(seed_, axis.stream0, k),
                              NormalFromCounter(seed_, axis.stream1, k));
    if (k == 0) {
      // Cholesky factor of P = [[2, 1], [1, 1]].
      constexpr double kRootHalf = 0.70710678118654752440;
      axis.z = Eigen::Vector2d(2.0 * kRootHalf * eta[0], kRootHalf * (eta[0] + eta[1]));
    } else {
      axis.z = axis.ad * axis.z + axis.lq * eta;
    }
    return axis.c * axis.z;
  };
  if (v_.on) wind += step(v_) * v_dir_;
  if (w_.on) wind[2] += step(w_);
  return wind;
}

}  // namespace quadsmc
