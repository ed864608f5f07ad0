#pragma once
/// @file Wind at the vehicle: none, a constant mean, or the mean plus Dryden turbulence
/// (docs/realism.md).
///
/// The turbulence is the MIL-F-8785C Dryden model: three independent Gaussian processes, each
/// unit white noise through a forming filter (V the frozen-turbulence speed, s the Laplace
/// variable),
///   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s),
///   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) (L_v / V) s) / (1 + (L_v / V) s)^2,
///   H_w(s)   likewise with sigma_w and L_w.
/// The lengths are 8785C's (L_v = L_u at low altitude); MIL-HDBK-1797 writes the same filters
/// with 2 L_v and 2 L_w and halves those lengths, so the spectra agree. Each filter is sampled
/// exactly at the step h (no Tustin or Euler approximation): the samples are the continuous
/// process at t_k = k h, so their stationary standard deviation is sigma whatever h is.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string_view>

#include "quadsmc/common/types.hpp"

namespace quadsmc {

enum class WindModel {
  kNone,      ///< no wind: WindField::Next() is zero
  kConstant,  ///< the mean only
  kDryden,    ///< the mean plus Dryden turbulence
};

/// The low-altitude model's range of `altitude` [m]: MIL-HDBK-1797's low-altitude rules hold
/// below 1000 ft (304.8 m); below 0.1 m L_w = h is shorter than the vehicle.
inline constexpr double kWindMinAltitude = 0.1;
inline constexpr double kWindMaxAltitude = 304.8;

struct WindConfig {
  WindModel model = WindModel::kNone;
  /// World-frame mean wind [m/s] (z up), used by kConstant and kDryden.
  Vec3 mean = Vec3::Zero();
  /// Height above ground [m] for the low-altitude Dryden scale lengths and intensities; finite,
  /// in [kWindMinAltitude, kWindMaxAltitude].
  double altitude = 2.0;
  /// W20: wind speed at 6 m (20 ft) [m/s]; sets sigma_w = 0.1 W20 (low-altitude rule); >= 0.
  double wind_at_6m = 0.0;
  /// Turbulence standard deviation per turbulence axis (u, v, w) [m/s]. NaN: from altitude and
  /// wind_at_6m by the low-altitude rules; given: finite and >= 0 (0: that axis is the mean).
  Vec3 sigma = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Scale lengths L_u, L_v, L_w [m]. NaN: from altitude; given: finite and > 0.
  Vec3 length_scale = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Frozen-turbulence speed V [m/s] (Taylor's hypothesis: the vehicle flies through a fixed
  /// spatial field at V, so a spatial frequency Omega is met at the time frequency V Omega).
  /// NaN: |mean| when that is > 0. A hovering vehicle in still mean air has no such speed, so
  /// kDryden with NaN airspeed and zero mean is a validation error: the user states V. Given:
  /// finite and > 0.
  double airspeed = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t seed = 1;

  /// Throws ValidationError naming "<prefix>.<field>", the value and the allowed range.
  void Validate(std::string_view prefix = "wind") const;
};

/// The Dryden parameters in force after the low-altitude rules: sigma and L per turbulence axis
/// (u, v, w) and V. airspeed is NaN where the config gives none and the mean is zero.
struct DrydenParameters {
  Vec3 sigma;
  Vec3 length;
  double airspeed;
};

/// The config's own sigma, length_scale and airspeed where given; otherwise (h the altitude in
/// ft) L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
/// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, V = |mean|.
DrydenParameters DrydenParametersOf(const WindConfig& c);

/// Wind velocity at the major steps t_k = k h: mean + turbulence, in world axes. Turbulence axes:
/// u along the mean wind's horizontal direction (world x when the mean has no horizontal part),
/// v horizontal and to its left (z cross u), w vertical (up).
///
/// Every draw is a pure function of (seed, stream, k): the wind at t_k is the same in every run
/// on every platform. Built once (validates the config); Next() allocates nothing.
class WindField {
 public:
  /// step h [s]: finite and > 0. Throws ValidationError for an invalid config or step.
  WindField(const WindConfig& config, double step);

  /// Back to t = 0: the same draws again.
  void Reset();
  /// The wind at t_k for the k-th call since construction or Reset (k = 0, 1, 2, ...).
  Vec3 Next();
  /// model != kNone.
  bool enabled() const { return model_ != WindModel::kNone; }
  /// The parameters in force (for the run's log and docs).
  const DrydenParameters& parameters() const { return parameters_; }

 private:
  /// One second-order (v or w) axis in normalised coordinates z whose stationary covariance is
  /// [[2, 1], [1, 1]]; the output is c z.
  struct SecondOrderAxis {
    Eigen::Matrix2d ad = Eigen::Matrix2d::Zero();  ///< exp(A h)
    Eigen::Matrix2d lq = Eigen::Matrix2d::Zero();  ///< lower Cholesky factor of Qd
    Eigen::RowVector2d c = Eigen::RowVector2d::Zero();
    Eigen::Vector2d z = Eigen::Vector2d::Zero();
    std::uint64_t stream0 = 0, stream1 = 0;
    bool on = false;  ///< sigma > 0
  };

  WindModel model_ = WindModel::kNone;
  std::uint64_t seed_ = 1;
  Vec3 mean_ = Vec3::Zero();
  Vec3 u_dir_ = Vec3::UnitX(), v_dir_ = Vec3::UnitY();
  DrydenParameters parameters_{};
  // First-order (u) axis: unit-variance state x, x+ = a x + b eta, output sigma_u x.
  double a_u_ = 0.0, b_u_ = 0.0, x_u_ = 0.0;
  std::uint64_t stream_u_ = 0;
  bool u_on_ = false;
  SecondOrderAxis v_, w_;
  std::uint64_t k_ = 0;  ///< the next sample's index
};

}  // namespace quadsmc
