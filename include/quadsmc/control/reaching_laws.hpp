#pragma once
/// @file Reaching laws and the adaptive gains mu1, mu2 as small pure functions (docs/model.md §7).
///
/// Notation of §7: s is the sliding variable s_i, z the integral state x_2. Each law returns the
/// reaching term R (§6: s' = R + what the controller does not cancel) and the rate of its
/// integral state. Every function is a template over the scalar T (double, or a SIMD batch of
/// doubles: quadsmc/math/scalar.hpp); the gains and forms are per-channel constants.

#include "quadsmc/math/scalar.hpp"

namespace quadsmc {

/// sgn with sgn(0) = 0 (§13 item 23, as MATLAB sign and the Simulink Sign block).
using math::Sgn;

/// §13 item 9.
enum class Mu1Form {
  kInverted,     ///< [eps + (1 - eps) e^{-a|s|^p}]^-1: 1 at s = 0, 1/eps as |s| -> inf (default)
  kNonInverted,  ///< eps + (1 - eps) e^{-a|s|^p}: 1 at s = 0, eps as |s| -> inf (rejected reading)
};

/// §13 item 10.
enum class Mu2Form {
  kRatio,         ///< (1 - e)/(eps + (1 - eps) e): 0 at s = 0, 1/eps at infinity (default)
  kOverEpsilon,   ///< (1 - e)/eps
  kUnity,         ///< 1 (plain super-twisting integral gain; diagnostic)
  kPaperLiteral,  ///< [eps + (eps - 1) e]^-1, singular at eps = 1/2 (unsafe)
};

/// Fallaha shape e^{-alpha |s|^p} (§7 "Configuration"; alpha = p = 1 by default).
struct MuShape {
  double alpha = 1.0;
  double p = 1.0;
};

/// e^{-alpha |s|^p}.
template <class T>
inline T MuKernel(const T& s, const MuShape& shape) {
  const T a = math::Abs(s);
  return math::Exp(-shape.alpha * (shape.p == 1.0 ? a : math::Pow(a, shape.p)));
}

template <class T>
inline T Mu1FromKernel(const T& e, double eps, Mu1Form form) {
  const T n = eps + (1.0 - eps) * e;
  return form == Mu1Form::kInverted ? T(1.0 / n) : n;
}

template <class T>
inline T Mu2FromKernel(const T& e, double eps, Mu2Form form) {
  switch (form) {
    case Mu2Form::kRatio:
      return (1.0 - e) / (eps + (1.0 - eps) * e);
    case Mu2Form::kOverEpsilon:
      return (1.0 - e) / eps;
    case Mu2Form::kUnity:
      return T(1.0);
    case Mu2Form::kPaperLiteral:
      return 1.0 / (eps + (eps - 1.0) * e);
  }
  return T(1.0);
}

/// mu1(s) of §7.
template <class T>
inline T Mu1(const T& s, double eps, Mu1Form form = Mu1Form::kInverted, MuShape shape = {}) {
  return Mu1FromKernel(MuKernel(s, shape), eps, form);
}
/// mu2(s) of §7.
template <class T>
inline T Mu2(const T& s, double eps, Mu2Form form = Mu2Form::kRatio, MuShape shape = {}) {
  return Mu2FromKernel(MuKernel(s, shape), eps, form);
}

/// What a reaching law gives for one channel at one instant.
template <class T>
struct ReachingTermT {
  T r = T(0.0);              ///< R_i, inside the acceleration-unit bracket (§9)
  T integral_rate = T(0.0);  ///< z_i' (0 for CSMC)
  T mu1 = T(1.0);            ///< mu1(s) (1 for CSMC and SOSMC, telemetry)
  T mu2 = T(1.0);            ///< mu2(s) (1 for CSMC and SOSMC, telemetry)
};
using ReachingTerm = ReachingTermT<double>;

/// CSMC: R = -K sgn(s) (§7).
template <class T>
inline ReachingTermT<T> CsmcReaching(const T& s, double k) {
  return {-k * Sgn(s), T(0.0), T(1.0), T(1.0)};
}

/// CSMC with a boundary layer: R = -K sat(s / Phi) (docs/baselines.md §3). Inside |s| <= Phi
/// the law is linear with slope K / Phi, which removes the switching and bounds the error
/// ultimately by Phi / c instead of driving it to zero.
template <class T>
inline ReachingTermT<T> BoundaryLayerReaching(const T& s, double k, double phi) {
  return {-k * math::Clamp(s / phi, -1.0, 1.0), T(0.0), T(1.0), T(1.0)};
}

/// SOSMC, standard super-twisting: R = -alpha |s|^{1/2} sgn(s) + z, z' = -gamma sgn(s) (§7).
template <class T>
inline ReachingTermT<T> SuperTwistingReaching(const T& s, const T& z, double alpha, double gamma) {
  const T sg = Sgn(s);
  return {-alpha * math::Sqrt(math::Abs(s)) * sg + z, -gamma * sg, T(1.0), T(1.0)};
}

/// Parameters of the ASOSMC law of one channel (§6 and §7, Eq. 11).
struct AsosmcChannel {
  double alpha, beta, gamma, epsilon;
  Mu1Form mu1_form = Mu1Form::kInverted;
  Mu2Form mu2_form = Mu2Form::kRatio;
  MuShape shape = {};
};

/// ASOSMC: R = -alpha |s|^{1/2} sgn(s) - beta mu1(s) s + z, z' = -gamma mu2(s) sgn(s).
template <class T>
inline ReachingTermT<T> AsosmcReaching(const T& s, const T& z, const AsosmcChannel& c) {
  const T e = MuKernel(s, c.shape);
  const T mu1 = Mu1FromKernel(e, c.epsilon, c.mu1_form);
  const T mu2 = Mu2FromKernel(e, c.epsilon, c.mu2_form);
  const T sg = Sgn(s);
  return {-c.alpha * math::Sqrt(math::Abs(s)) * sg - c.beta * mu1 * s + z, -c.gamma * mu2 * sg, mu1,
          mu2};
}

}  // namespace quadsmc
