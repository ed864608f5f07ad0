#pragma once
/// @file Robustness of the super-twisting algorithm (STA) to a perturbation with a bounded
/// derivative, and that bound computed from a scenario's disturbance (docs/model.md §8 item 3,
/// §10).
///
/// With the disturbance d(t) of one channel, s' = R + d (acceleration mode, docs/model.md §10) and
/// the integral state z of the reaching law, x2 = z + d obeys
///   x1' = -k1 |x1|^{1/2} sgn(x1) + x2,   x2' = -k2 sgn(x1) + rho(t),   rho = d',  |rho| <= L,
/// the perturbed STA of Moreno and Osorio with rho1 = 0 and |rho2| <= delta2 = L.

#include <string>
#include <vector>

#include "quadsmc/common/types.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/model/model_options.hpp"
#include "quadsmc/model/vehicle_parameters.hpp"
#include "quadsmc/stability/lyapunov.hpp"

namespace quadsmc::stability {

/// One term rho(tau) = amplitude cos(frequency tau + phase) of a perturbation of the x2 channel;
/// tau is the time since the disturbance's onset.
struct PerturbationTerm {
  double amplitude = 0.0;  ///< [s-units / s^2 per s], i.e. m/s^3 or rad/s^3
  double frequency = 0.0;  ///< [rad/s]
  double phase = 0.0;      ///< [rad]
};

/// sum |amplitude|: the bound L on |rho| (attained when the terms share a frequency and phase).
double PerturbationBound(const std::vector<PerturbationTerm>& terms);

/// A jump of d(t): there |d'| is unbounded, so no Lipschitz bound covers it. A jump of d is a
/// jump of x2 = z + d, i.e. a new initial condition for the STA, after which the bound L applies.
struct DisturbanceJump {
  double time = 0.0;    ///< [s]
  double change = 0.0;  ///< d(t+) - d(t-) in acceleration units (m/s^2, rad/s^2)
};

/// The derivative bound of one channel's disturbance, in the units of s' (acceleration units,
/// docs/model.md §9): generalized-force disturbances are divided by the nominal m or I.
struct ChannelDerivativeBound {
  Axis axis = kX;
  bool active = false;     ///< some non-zero component acts on this axis before the horizon
  double onset = 0.0;      ///< earliest start of an active component [s] (0 when none)
  double lipschitz = 0.0;  ///< L = sup |d'| between jumps (sum |scale A w| over sinusoids)
  double magnitude = 0.0;  ///< D = sup |d| (sum |scale A| over the active components)
  std::vector<DisturbanceJump> jumps;  ///< instants of unbounded |d'| (step edges, gated starts)
  std::vector<PerturbationTerm> rate_terms;  ///< d' after the onset, as cosine terms
  double divisor = 1.0;                      ///< 1, or the nominal m / I in generalized-force mode
  /// "L = 0.25 m/s^3 between jumps; d jumps by 0.325 at t = 30 s" or "no disturbance".
  std::string Describe() const;
};

/// L and the jumps of axis `axis` over [0, horizon) from the scenario's disturbance definition:
/// a sinusoid A sin(w t + phi) has |d'| <= |A| w; a step has an unbounded derivative at its edges;
/// a gated sinusoid jumps at its start by A sin(w t0 + phi) (docs/model.md §10 default gating).
ChannelDerivativeBound DisturbanceDerivativeBound(const DisturbanceSpec& disturbance, Axis axis,
                                                  DisturbanceMode mode,
                                                  const VehicleParameters& nominal, double horizon);

/// The STA's known conditions for |rho2| <= delta2 = L (and |rho1| <= delta1 |x1|^{1/2}).
struct SuperTwistingRobustness {
  double lipschitz = 0.0;  ///< L (delta2)
  double delta1 = 0.0;
  /// Necessary: k2 > L. Otherwise rho can hold x2 away from 0 (sgn cannot outweigh it).
  bool necessary_met = false;
  /// Moreno-Osorio sufficient bound on k2 (+inf when k1 <= 2 delta1).
  double k2_required = 0.0;
  /// Moreno-Osorio sufficient conditions: k1 > 2 delta1 and k2 > k2_required.
  bool sufficient_met = false;
  std::string Describe() const;
};

/// Moreno and Osorio, "A Lyapunov approach to second-order sliding mode controllers and
/// observers", IEEE CDC 2008, and "Strict Lyapunov functions for the super-twisting algorithm",
/// IEEE TAC 57(4):1035-1040, 2012: for x1' = -k1 |x1|^{1/2} sgn x1 + x2 + rho1,
/// x2' = -k2 sgn x1 + rho2 with |rho1| <= delta1 |x1|^{1/2}, |rho2| <= delta2, the origin is
/// robustly finite-time stable if
///   k1 > 2 delta1,   k2 > k1 (5 delta1 k1 + 6 delta2 + 4 (delta1 + delta2 / k1)^2)
///                             / (2 (k1 - 2 delta1)).
/// With delta1 = 0 the second reads k2 > 3 L + 2 L^2 / k1^2. k1 = a and k2 = b are the frozen
/// gains (docs/model.md §13 item 28), so for ASOSMC this is evaluated at frozen mu1, mu2 only.
SuperTwistingRobustness CheckSuperTwistingRobustness(const FrozenGains& g, double lipschitz,
                                                     double delta1 = 0.0);

}  // namespace quadsmc::stability
