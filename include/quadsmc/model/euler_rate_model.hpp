#pragma once
/// @file The paper's six-degree-of-freedom Euler-rate model, Eq. 1 (docs/model.md §2).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string_view>

#include "quadsmc/common/types.hpp"
#include "quadsmc/model/euler_rate_coefficients.hpp"
#include "quadsmc/model/euler_trig.hpp"
#include "quadsmc/model/mixer.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/model/vehicle_measurement.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/simulation/divergence.hpp"
#include "quadsmc/simulation/log.hpp"

namespace quadsmc {

/// X' = f(X, u, d) of docs/model.md §2 for scalar T (double, or a SIMD batch of doubles):
/// x = [x y z phi theta psi x' y' z' p q r], `trig` the sines and cosines of x's Euler angles,
/// u = (u1, u2, u3, u4), omega the signed rotor-speed sum, d the disturbance (§10), `wind` the
/// world-frame wind velocity (the translational drag acts on the air-relative velocity,
/// docs/realism.md). Any containers indexable by [i] with elements of T. Pure, no allocation.
/// `k` is an EulerRateCoefficients, or the same fields with one value per lane.
template <class T, class K, class X, class U, class D, class W, class XDot>
[[gnu::always_inline]] inline void EulerRateRightHandSide(const K& k, const X& x,
                                                          const EulerTrigT<T>& trig, const U& u,
                                                          const T& omega, const D& d, const W& wind,
                                                          XDot& xdot) {
  const T vx = x[6], vy = x[7], vz = x[8];
  const T p = x[9], q = x[10], r = x[11];
  const T sf = trig.sin_phi, cf = trig.cos_phi;
  const T st = trig.sin_theta, ct = trig.cos_theta;
  const T sp = trig.sin_psi, cp = trig.cos_psi;
  const T u1m = u[0] * k.inv_mass;
  std::array<T, 6> dd;
  for (int i = 0; i < 6; ++i) dd[i] = d[i] * k.disturbance_gain[i];

  xdot[0] = vx;
  xdot[1] = vy;
  xdot[2] = vz;
  xdot[3] = p;  // p = phi', q = theta', r = psi' (no W(eta), docs/model.md §1)
  xdot[4] = q;
  xdot[5] = r;
  // Translational rows of §2.
  xdot[6] = u1m * (cf * st * cp + sf * sp) - k.lin_drag_over_mass[0] * (vx - wind[0]) + dd[0];
  xdot[7] = u1m * (cf * st * sp - sf * cp) - k.lin_drag_over_mass[1] * (vy - wind[1]) + dd[1];
  xdot[8] = u1m * cf * ct + k.gravity_signed - k.lin_drag_over_mass[2] * (vz - wind[2]) + dd[2];
  // Rotational rows of §2.
  xdot[9] = q * r * k.roll_coupling + k.roll_gyro * q * omega + k.roll_input * u[1] -
            k.roll_drag * p + dd[3];
  xdot[10] = p * r * k.pitch_coupling + k.pitch_gyro * p * omega + k.pitch_input * u[2] -
             k.pitch_drag * q + dd[4];
  xdot[11] = p * q * k.yaw_coupling + k.yaw_input * u[3] - k.yaw_drag * r + dd[5];
}

/// The mixer inverse of docs/model.md §3 for scalar T: w_i = sqrt(max((M^-1 u)_i, 0)) and the
/// signed sum omega = sum_i spin_i w_i, each sum taken left to right (so a lane of a batch and
/// a flight alone add in the same order). `inverse(i, j)` and `spin[i]` are the mixer's, or the
/// same with one value per lane.
template <class T, class M, class S, class U, class W>
[[gnu::always_inline]] inline void RotorSpeedsAndSum(const M& inverse, const S& spin, const U& u,
                                                     W& speeds, T& omega) {
  for (int i = 0; i < 4; ++i) {
    const T w2 =
        inverse(i, 0) * u[0] + inverse(i, 1) * u[1] + inverse(i, 2) * u[2] + inverse(i, 3) * u[3];
    speeds[i] = math::Sqrt(math::Max(w2, T(0.0)));
  }
  omega = spin[0] * speeds[0] + spin[1] * speeds[1] + spin[2] * speeds[2] + spin[3] * speeds[3];
}

/// The plant of docs/model.md §2: states X = [x y z phi theta psi], p = phi', q = theta',
/// r = psi' integrated directly (no W(eta) matrix: the paper's simplified near-hover model).
/// It satisfies the PlantModel concept (quadsmc/simulation/concepts.hpp).
class EulerRateModel {
 public:
  static constexpr std::string_view kName = "euler-rate";
  static constexpr std::string_view kHelp =
      "the paper's Euler-rate model: Euler angles and their rates integrated directly, inputs "
      "applied instantly (docs/model.md §2)";
  static constexpr int kStateSize = 12;
  /// [x y z phi theta psi x' y' z' p q r]
  using State = Eigen::Matrix<double, kStateSize, 1>;
  static constexpr std::array<std::string_view, kStateSize> kStateNames = {
      "x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};
  /// Its own log columns: none (every state is a common column).
  static constexpr std::array<std::string_view, 0> kLogColumns = {};

  /// Inputs held over an integration step, with what the mixer derives from them once.
  struct Input {
    Vec4 u = Vec4::Zero();             ///< u1 [N], u2 [N], u3 [N], u4 [N m]
    Vec4 rotor_speeds = Vec4::Zero();  ///< w_i [rad/s] from the mixer inverse (§3)
    double omega = 0.0;                ///< signed sum -w1 + w2 - w3 + w4 [rad/s]
    Vec3 wind = Vec3::Zero();  ///< world-frame wind [m/s], set by the loop at every major step
  };

  EulerRateModel(const VehicleParameters& params, const ModelOptions& options);

  /// Mixer inverse and signed speed sum for a held input (§3). Pure.
  Input PrepareInput(const Vec4& u) const;

  /// X' = f(X, u, d) of §2 with the disturbance d added per §10. Pure, no allocation.
  [[gnu::always_inline]] void Derivative(const State& x, const Input& input,
                                         const Vec6& disturbance, State& xdot) const {
    Derivative(x, TrigOf(x), input, disturbance, xdot);
  }
  /// The same X' with the sines and cosines of x's Euler angles given: `trig` must be
  /// EulerTrigOf(x[3], x[4], x[5]); the result is then bit-identical to the overload above.
  [[gnu::always_inline]] void Derivative(const State& x, const EulerTrig& trig, const Input& input,
                                         const Vec6& disturbance, State& xdot) const {
    EulerRateRightHandSide(k_, x, trig, input.u, input.omega, disturbance, input.wind, xdot);
  }
  /// The same X' at the state whose measurement is m (= Measure(x)): shares its trigonometry.
  [[gnu::always_inline]] void Derivative(const State& x, const VehicleMeasurement& m,
                                         const Input& input, const Vec6& disturbance,
                                         State& xdot) const {
    Derivative(x, m.trig, input, disturbance, xdot);
  }

  /// EulerTrigOf the state's Euler angles.
  static EulerTrig TrigOf(const State& x) { return EulerTrigOf(x[3], x[4], x[5]); }

  VehicleMeasurement Measure(const State& x) const {
    VehicleMeasurement m;
    m.position = x.segment<3>(0);
    m.euler = x.segment<3>(3);
    m.velocity = x.segment<3>(6);
    m.euler_rates = x.segment<3>(9);
    m.trig = TrigOf(x);
    return m;
  }
  State StateFrom(const InitialCondition& c) const;

  /// The first non-finite state, else the first tilt angle beyond its limit, else the first
  /// position coordinate beyond its bound.
  static Divergence Check(const State& x, const DivergenceLimits& limits) {
    for (int i = 0; i < kStateSize; ++i)
      if (!std::isfinite(x[i]))
        return {DivergenceReason::kNonFiniteState, kStateNames[i], x[i], 0.0};
    for (int i : {3, 4})
      if (std::abs(x[i]) > limits.max_tilt)
        return {DivergenceReason::kAttitudeLimit, kStateNames[i], x[i], limits.max_tilt};
    for (int i = 0; i < 3; ++i)
      if (std::abs(x[i]) > limits.max_position)
        return {DivergenceReason::kPositionLimit, kStateNames[i], x[i], limits.max_position};
    return {};
  }

  /// The rotor speeds of the held input (the plant's own columns: none).
  [[gnu::always_inline]] static void LogTo(const State& /*x*/, const Input& input, LogRow& row) {
    for (int i = 0; i < 4; ++i) row.rotor_speeds[i] = input.rotor_speeds[i];
  }

  const VehicleParameters& parameters() const { return params_; }
  const Mixer& mixer() const { return mixer_; }
  const EulerRateCoefficients& coefficients() const { return k_; }

 private:
  VehicleParameters params_;
  ModelOptions options_;
  Mixer mixer_;
  EulerRateCoefficients k_;
};

}  // namespace quadsmc
