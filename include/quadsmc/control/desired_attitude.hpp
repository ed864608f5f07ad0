#pragma once
/// @file Eq. 3 and Eq. 4 (docs/model.md §4): virtual inputs <-> thrust and desired roll/pitch.
/// Pure.

#include <cmath>

#include "quadsmc/common/types.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

struct DesiredTilt {
  double roll = 0.0;   ///< phi_d [rad]
  double pitch = 0.0;  ///< theta_d [rad]
};

/// Eq. 3: (u_x, u_y, u_z) = u1 R e_z for thrust u1 and attitude (phi, theta, psi).
inline Vec3 VirtualInputsFromThrust(double u1, double phi, double theta, double psi) {
  const double cf = math::Cos(phi), sf = math::Sin(phi), ct = math::Cos(theta), st = math::Sin(theta);
  const double cp = math::Cos(psi), sp = math::Sin(psi);
  return {u1 * (cf * st * cp + sf * sp), u1 * (cf * st * sp - sf * cp), u1 * cf * ct};
}

/// Eq. 4 with the cosine and sine of psi_d given, for scalar T: theta_d first, then phi_d.
template <class T, class V>
inline void DesiredTiltWithYawTrig(const V& u_virtual, double cos_yaw, double sin_yaw, T& roll,
                                   T& pitch) {
  pitch = math::Atan((u_virtual[0] * cos_yaw + u_virtual[1] * sin_yaw) / u_virtual[2]);
  roll = math::Atan(math::Cos(pitch) * (u_virtual[0] * sin_yaw - u_virtual[1] * cos_yaw) /
                    u_virtual[2]);
}

/// Eq. 4: theta_d = atan[(u_x c psi_d + u_y s psi_d)/u_z], then
/// phi_d = atan[c theta_d (u_x s psi_d - u_y c psi_d)/u_z]. Needs u_z > 0 (guarded by the caller).
inline DesiredTilt DesiredTiltFromVirtualInputs(const Vec3& u_virtual, double psi_d) {
  const double cp = math::Cos(psi_d), sp = math::Sin(psi_d);
  const double pitch = math::Atan((u_virtual.x() * cp + u_virtual.y() * sp) / u_virtual.z());
  const double roll =
      math::Atan(math::Cos(pitch) * (u_virtual.x() * sp - u_virtual.y() * cp) / u_virtual.z());
  return {roll, pitch};
}

/// Angle wrapped to [-pi, pi) (docs/model.md §1, yaw and its error).
inline double WrapAngle(double a) {
  if (a >= -kPi && a < kPi) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace quadsmc
