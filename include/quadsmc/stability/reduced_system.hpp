#pragma once
/// @file Numerical check of the finite-time bound: the reduced two-state system integrated from
/// x0 with a fixed small step, and the time after which it stays at the origin (docs/model.md §8).
///
/// Models (x1 = s, x2 = integral state plus disturbance, rho = d'):
///   frozen STA (docs/model.md §8 Eq. 12):  x1' = -a |x1|^{1/2} sgn x1 + x2,  x2' = -b sgn x1 +
///   rho(t); ASOSMC reaching law (Eq. 11): x1' = -alpha |x1|^{1/2} sgn x1 - beta mu1(x1) x1 + x2,
///                                 x2' = -gamma mu2(x1) sgn x1 + rho(t).
/// The right-hand side is discontinuous at x1 = 0: a fixed-step explicit method chatters there
/// with |x2| of the order b h, so the convergence band has a floor proportional to h.

#include <cstddef>
#include <string>
#include <vector>

#include "quadsmc/control/reaching_laws.hpp"
#include "quadsmc/integration/explicit_rk.hpp"
#include "quadsmc/stability/lyapunov.hpp"
#include "quadsmc/stability/robustness.hpp"

namespace quadsmc::stability {

/// How the reduced system is integrated and when it counts as converged.
struct ReducedSimulationOptions {
  double step = 1e-4;      ///< largest step h [s]; reduced further by ChooseStepAndBands
  double min_step = 1e-6;  ///< smallest step the refinement may choose [s]
  double horizon = 100.0;  ///< longest simulated time [s] (also capped at T(x0) when certified)
  double max_steps = 1e8;  ///< the refinement keeps horizon / h below this
  IntegratorKind integrator = IntegratorKind::kEuler;  ///< explicit Euler, RK4 or ode3
  double tolerance_x1 = 1e-3;                          ///< band |x1| <= tol_x1 [units of s]
  double tolerance_x2 = 1e-2;  ///< band |x2| <= tol_x2 [units of s per second]
  /// Converged once inside the band for max(min_dwell, dwell_factor * entry time) [s]: long
  /// enough to see it stays, without integrating the whole (very conservative) T(x0).
  double min_dwell = 1.0;
  double dwell_factor = 1.0;

  /// Throws ValidationError naming "reduced.<field>": steps, horizon, tolerances > 0 and finite,
  /// min_step <= step, max_steps in [1, 2e9], dwell values >= 0.
  void Validate() const;
};

/// The step and bands one run uses.
struct StepAndBands {
  double step = 0.0;
  double tolerance_x1 = 0.0, tolerance_x2 = 0.0;
};

/// Chattering scales of a fixed-step explicit STA (or a sampled STA controller) with gains a, b:
/// the run does not settle at the origin but in a band |x1| <= h^2 x1, |x2| <= h x2 (homogeneity:
/// x1 scales as h^2, x2 as h), with r = max(1, b^{1/2}/a),
///   x1 = a^2 / 2 + b r^2,   x2 = max(b r, a^2 / 4).
/// Measured with Euler and RK4 over a in [0.01, 50], b in [0.01, 100], h in {1e-4, 1e-3}, the band
/// never exceeded 2.5 times these scales (|x1| <= 0.45 (h a)^2 and |x2| <= 0.2 h a^2 where the
/// a terms dominate), so kChatterMargin = 4 of them is a safe floor for "converged".
struct ChatterScale {
  double x1 = 0.0;  ///< multiplies h^2
  double x2 = 0.0;  ///< multiplies h
};
ChatterScale DiscretisationChatter(double a, double b);
inline constexpr double kChatterMargin = 4.0;

/// The step is reduced from options.step until kChatterMargin times the chattering band lies
/// inside the requested tolerances (bounded below by min_step and by horizon / max_steps); the
/// bands are the tolerances, raised to that floor at the chosen step.
StepAndBands ChooseStepAndBands(const ReducedSimulationOptions& options, double a, double b,
                                double horizon);

/// What one reduced-system run measured.
struct ConvergenceMeasurement {
  bool converged = false;  ///< stayed in the band for the dwell time before the horizon
  double time = 0.0;       ///< first instant after which the state stayed in the band [s]
  double simulated = 0.0;  ///< time actually integrated [s]
  double horizon = 0.0;    ///< time the run was allowed [s]
  double step = 0.0;       ///< h used [s]
  double tolerance_x1 = 0.0, tolerance_x2 = 0.0;  ///< bands in force
  double final_x1 = 0.0, final_x2 = 0.0;
  bool perturbed = false;
  double perturbation_bound = 0.0;  ///< L of rho (0 without perturbation)
  std::size_t steps = 0;
  /// "converged at t = 2.31 s" or "not converged within 100 s (x1 = 0.2, x2 = 0.01)".
  std::string Describe() const;
};

/// Frozen-gain STA (Eq. 12 with k3) from x0; rho from `perturbation` (empty: unperturbed).
/// `horizon` overrides options.horizon when positive (e.g. min(T(x0), horizon)).
ConvergenceMeasurement SimulateFrozenSuperTwisting(
    const FrozenGains& g, const Vec2& x0, const std::vector<PerturbationTerm>& perturbation,
    const ReducedSimulationOptions& options, double horizon = 0.0);

/// The ASOSMC reaching law Eq. 11 with state-dependent mu1(x1), mu2(x1), from x0. The step and
/// bands use the largest a = alpha + beta mu1 and b = gamma mu2 over s.
ConvergenceMeasurement SimulateAsosmcReachingLaw(const AsosmcChannel& channel, const Vec2& x0,
                                                 const std::vector<PerturbationTerm>& perturbation,
                                                 const ReducedSimulationOptions& options,
                                                 double horizon = 0.0);

}  // namespace quadsmc::stability
