#pragma once
/// @file Sines and cosines of the Z-Y-X Euler angles of one state, computed once.

#include "quadsmc/math/packed.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

/// sin and cos of (phi, theta, psi), for scalar T. A plant computes them once per evaluation of
/// a state and hands them to its own right-hand side (docs/model.md §2) and, through the
/// measurement, to the controller's thrust (§4), instead of each calling sin and cos again on
/// the same angles: same values, bit for bit.
template <class T>
struct EulerTrigT {
  T sin_phi = T(0.0), cos_phi = T(1.0);
  T sin_theta = T(0.0), cos_theta = T(1.0);
  T sin_psi = T(0.0), cos_psi = T(1.0);
};
using EulerTrig = EulerTrigT<double>;

/// The sines and cosines of (phi, theta, psi) [rad], one SinCos per angle (a batch: one vector
/// call per angle, each over every lane).
template <class T>
inline EulerTrigT<T> EulerTrigOf(const T& phi, const T& theta, const T& psi) {
  EulerTrigT<T> e;
  math::SinCos(phi, e.sin_phi, e.cos_phi);
  math::SinCos(theta, e.sin_theta, e.cos_theta);
  math::SinCos(psi, e.sin_psi, e.cos_psi);
  return e;
}

/// The same for one double each: the three angles in one vector call (math::SinCos3), the same
/// bits as three SinCos.
inline EulerTrig EulerTrigOf(double phi, double theta, double psi) {
  const double x[3] = {phi, theta, psi};
  double s[3], c[3];
  math::SinCos3(x, s, c);
  EulerTrig e;
  e.sin_phi = s[0];
  e.cos_phi = c[0];
  e.sin_theta = s[1];
  e.cos_theta = c[1];
  e.sin_psi = s[2];
  e.cos_psi = c[2];
  return e;
}

}  // namespace quadsmc
