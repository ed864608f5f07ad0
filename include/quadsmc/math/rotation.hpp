#pragma once
/// @file Rotations shared by the rigid-body controllers: hat and vee, the Z-Y-X Euler kinematics
/// of docs/model.md §1, and unit quaternions.
///
/// Frames: world W with z up, body B with x forward, y left, z up (docs/model.md §1). R_WB maps
/// body coordinates to world coordinates; a quaternion q_WB is the same rotation, Hamilton
/// convention (w, x, y, z). Pure functions, fixed-size types, no allocation.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "quadsmc/common/types.hpp"
#include "quadsmc/math/scalar.hpp"
#include "quadsmc/model/euler_trig.hpp"

namespace quadsmc {

using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// The skew-symmetric matrix of v: Hat(v) w = v x w.
inline Mat3 Hat(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// The inverse of Hat on skew-symmetric matrices: (S(2,1), S(0,2), S(1,0)).
inline Vec3 Vee(const Mat3& s) { return Vec3(s(2, 1), s(0, 2), s(1, 0)); }

/// R_WB = Rz(psi) Ry(theta) Rx(phi) of the Z-Y-X Euler angles whose sines and cosines are `e`;
/// its third column is the thrust direction of docs/model.md §1.
inline Mat3 RotationFromEuler(const EulerTrig& e) {
  const double sf = e.sin_phi, cf = e.cos_phi, st = e.sin_theta, ct = e.cos_theta;
  const double sp = e.sin_psi, cp = e.cos_psi;
  Mat3 r;
  r << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,   //
      -st, sf * ct, cf * ct;
  return r;
}

/// The body angular velocity w_WB_B = W(eta) eta' of the Z-Y-X Euler rates eta' [rad/s]:
/// Hat(w) = R^T R' exactly (the plant of docs/model.md §1 integrates eta' itself).
inline Vec3 BodyRatesFromEulerRates(const EulerTrig& e, const Vec3& euler_rates) {
  const double dphi = euler_rates[0], dtheta = euler_rates[1], dpsi = euler_rates[2];
  return Vec3(dphi - e.sin_theta * dpsi, e.cos_phi * dtheta + e.sin_phi * e.cos_theta * dpsi,
              -e.sin_phi * dtheta + e.cos_phi * e.cos_theta * dpsi);
}

/// The Z-Y-X Euler angles (phi, theta, psi) of R, theta in [-pi/2, pi/2], phi and psi in
/// (-pi, pi]: the inverse of RotationFromEuler away from theta = +-pi/2.
inline Vec3 EulerFromRotation(const Mat3& r) {
  return Vec3(math::Atan2(r(2, 1), r(2, 2)),
              math::Atan2(-r(2, 0), math::Sqrt(r(2, 1) * r(2, 1) + r(2, 2) * r(2, 2))),
              math::Atan2(r(1, 0), r(0, 0)));
}

/// The unit quaternion of a rotation matrix (Shepperd's method: the largest of the four
/// candidate pivots, so no division by a small number), with w >= 0.
inline Quat QuaternionFromRotation(const Mat3& r) {
  const double tr = r.trace();
  double w, x, y, z;
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const double s = 2.0 * math::Sqrt(1.0 + tr);  // s = 4 w
    w = 0.25 * s;
    x = (r(2, 1) - r(1, 2)) / s;
    y = (r(0, 2) - r(2, 0)) / s;
    z = (r(1, 0) - r(0, 1)) / s;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double s = 2.0 * math::Sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2));  // s = 4 x
    w = (r(2, 1) - r(1, 2)) / s;
    x = 0.25 * s;
    y = (r(0, 1) + r(1, 0)) / s;
    z = (r(0, 2) + r(2, 0)) / s;
  } else if (r(1, 1) >= r(2, 2)) {
    const double s = 2.0 * math::Sqrt(1.0 + r(1, 1) - r(0, 0) - r(2, 2));  // s = 4 y
    w = (r(0, 2) - r(2, 0)) / s;
    x = (r(0, 1) + r(1, 0)) / s;
    y = 0.25 * s;
    z = (r(1, 2) + r(2, 1)) / s;
  } else {
    const double s = 2.0 * math::Sqrt(1.0 + r(2, 2) - r(0, 0) - r(1, 1));  // s = 4 z
    w = (r(1, 0) - r(0, 1)) / s;
    x = (r(0, 2) + r(2, 0)) / s;
    y = (r(1, 2) + r(2, 1)) / s;
    z = 0.25 * s;
  }
  return w < 0.0 ? Quat(-w, -x, -y, -z) : Quat(w, x, y, z);
}

/// q scaled to unit norm (math layer, not Eigen's normalized()).
inline Quat Normalised(const Quat& q) {
  const double n = math::Sqrt(q.w() * q.w() + q.vec().squaredNorm());
  return Quat(q.w() / n, q.x() / n, q.y() / n, q.z() / n);
}

/// q or -q, whichever has w >= 0: the same rotation, by the shorter way.
inline Quat Canonical(const Quat& q) {
  return q.w() < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

/// The shortest-arc rotation that turns the unit vector `from` into the unit vector `to`
/// (half-way quaternion). For opposite vectors the axis is `from` x the world axis least
/// aligned with it.
inline Quat ShortestArc(const Vec3& from, const Vec3& to) {
  // |from x to| below 1e-10 (of unit vectors) is parallel at double precision.
  constexpr double kParallelSquared = 1e-20;
  Vec3 axis = from.cross(to);
  const double dot = from.dot(to);
  double w;
  if (axis.squaredNorm() < kParallelSquared && dot < 0.0) {
    const Vec3 a = from.cwiseAbs();
    Vec3 least = Vec3::UnitZ();
    if (a.x() < a.y() && a.x() < a.z()) least = Vec3::UnitX();
    if (a.y() <= a.x() && a.y() < a.z()) least = Vec3::UnitY();
    axis = from.cross(least);
    w = 0.0;
  } else {
    w = dot + 1.0;  // |from| |to| = 1
  }
  return Normalised(Quat(w, axis.x(), axis.y(), axis.z()));
}

}  // namespace quadsmc
