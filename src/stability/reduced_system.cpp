#include "quadsmc/stability/reduced_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc::stability {

namespace {

double Rho(const std::vector<PerturbationTerm>& terms, double t) {
  double r = 0.0;
  for (const auto& p : terms) r += p.amplitude * math::Cos(p.frequency * t + p.phase);
  return r;
}

// Integrates x' = f(t, x) from x0 and records the instant after which x stays in the band.
// Fixed-size state, no allocation in the loop.
template <class F>
ConvergenceMeasurement Run(F& f, const Vec2& x0, const ReducedSimulationOptions& o, double horizon,
                           const StepAndBands& sb) {
  ConvergenceMeasurement m;
  m.horizon = horizon;
  m.step = sb.step;
  m.tolerance_x1 = sb.tolerance_x1;
  m.tolerance_x2 = sb.tolerance_x2;
  const double tol1 = sb.tolerance_x1, tol2 = sb.tolerance_x2, h = sb.step;
  const auto in_band = [&](const Vec2& x) {
    return std::abs(x(0)) <= tol1 && std::abs(x(1)) <= tol2;
  };
  const auto n_max = static_cast<std::size_t>(std::ceil(horizon / h));
  Vec2 x = x0;
  double entry = in_band(x) ? 0.0 : -1.0;
  double t = 0.0;
  std::size_t k = 0;
  bool finite = true;
  const auto dwelled = [&] {
    return entry >= 0.0 && t - entry >= std::max(o.min_dwell, o.dwell_factor * entry);
  };
  WithTableau(o.integrator, [&](auto tableau) {
    using Tableau = decltype(tableau);
    RkWorkspace<Tableau, Vec2> w;
    for (k = 0; k < n_max && !dwelled(); ++k) {
      ExplicitRkStep<Tableau>(f, t, h, x, w);
      t = static_cast<double>(k + 1) * h;  // no accumulated rounding in t
      if (!x.allFinite()) {
        finite = false;
        ++k;
        break;
      }
      if (in_band(x)) {
        if (entry < 0.0) entry = t;
      } else {
        entry = -1.0;
      }
    }
  });
  m.steps = k;
  m.simulated = t;
  m.final_x1 = x(0);
  m.final_x2 = x(1);
  m.converged = finite && dwelled();
  m.time = m.converged ? entry : 0.0;
  return m;
}

std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

double EffectiveHorizon(const ReducedSimulationOptions& o, double horizon) {
  return horizon > 0.0 ? std::min(horizon, o.horizon) : o.horizon;
}

}  // namespace

void ReducedSimulationOptions::Validate() const {
  RequirePositive("reduced.step", step);
  RequirePositive("reduced.min_step", min_step);
  if (min_step > step) {
    throw ValidationError("reduced.min_step", FormatDouble(min_step),
                          "<= reduced.step = " + FormatDouble(step));
  }
  RequirePositive("reduced.horizon", horizon);
  // 2e9 steps of a 2-state system take about ten seconds: the largest run worth allowing.
  RequireClosedInterval("reduced.max_steps", max_steps, 1.0, 2e9);
  RequirePositive("reduced.tolerance_x1", tolerance_x1);
  RequirePositive("reduced.tolerance_x2", tolerance_x2);
  RequireNonNegative("reduced.min_dwell", min_dwell);
  RequireNonNegative("reduced.dwell_factor", dwell_factor);
}

ChatterScale DiscretisationChatter(double a, double b) {
  a = std::abs(a);
  b = std::abs(b);
  const double r = a > 0.0 ? std::max(1.0, math::Sqrt(b) / a) : 1.0;
  return {0.5 * a * a + b * r * r, std::max(b * r, 0.25 * a * a)};
}

StepAndBands ChooseStepAndBands(const ReducedSimulationOptions& o, double a, double b,
                                double horizon) {
  const ChatterScale c = DiscretisationChatter(a, b);
  double h = o.step;
  if (c.x2 > 0.0) h = std::min(h, o.tolerance_x2 / (kChatterMargin * c.x2));
  if (c.x1 > 0.0) h = std::min(h, math::Sqrt(o.tolerance_x1 / (kChatterMargin * c.x1)));
  h = std::max({h, o.min_step, horizon / o.max_steps});
  StepAndBands sb;
  sb.step = h;
  sb.tolerance_x1 = std::max(o.tolerance_x1, kChatterMargin * h * h * c.x1);
  sb.tolerance_x2 = std::max(o.tolerance_x2, kChatterMargin * h * c.x2);
  return sb;
}

ConvergenceMeasurement SimulateFrozenSuperTwisting(
    const FrozenGains& g, const Vec2& x0, const std::vector<PerturbationTerm>& perturbation,
    const ReducedSimulationOptions& options, double horizon) {
  options.Validate();
  const double span = EffectiveHorizon(options, horizon);
  const StepAndBands sb = ChooseStepAndBands(options, g.a, g.b, span);
  auto f = [&](double t, const Vec2& x, Vec2& xdot) {
    const double sg = Sgn(x(0));
    xdot(0) = -g.a * math::Sqrt(std::abs(x(0))) * sg + x(1);  // docs/model.md §8 Eq. 12
    xdot(1) = -g.b * sg + Rho(perturbation, t);
  };
  ConvergenceMeasurement m = Run(f, x0, options, span, sb);
  m.perturbed = !perturbation.empty();
  m.perturbation_bound = PerturbationBound(perturbation);
  return m;
}

ConvergenceMeasurement SimulateAsosmcReachingLaw(const AsosmcChannel& c, const Vec2& x0,
                                                 const std::vector<PerturbationTerm>& perturbation,
                                                 const ReducedSimulationOptions& options,
                                                 double horizon) {
  options.Validate();
  const double span = EffectiveHorizon(options, horizon);
  const double mu1_max = std::max(Mu1FromKernel(1.0, c.epsilon, c.mu1_form),
                                  Mu1FromKernel(0.0, c.epsilon, c.mu1_form));
  const double mu2_max = std::max(std::abs(Mu2FromKernel(1.0, c.epsilon, c.mu2_form)),
                                  std::abs(Mu2FromKernel(0.0, c.epsilon, c.mu2_form)));
  const StepAndBands sb =
      ChooseStepAndBands(options, c.alpha + c.beta * mu1_max, c.gamma * mu2_max, span);
  auto f = [&](double t, const Vec2& x, Vec2& xdot) {
    const ReachingTerm r = AsosmcReaching(x(0), x(1), c);  // docs/model.md §7 Eq. 11
    xdot(0) = r.r;
    xdot(1) = r.integral_rate + Rho(perturbation, t);
  };
  ConvergenceMeasurement m = Run(f, x0, options, span, sb);
  m.perturbed = !perturbation.empty();
  m.perturbation_bound = PerturbationBound(perturbation);
  return m;
}

std::string ConvergenceMeasurement::Describe() const {
  if (converged) return "converged at t = " + Num(time) + " s";
  return "not converged within " + Num(simulated) + " s (x1 = " + Num(final_x1) +
         ", x2 = " + Num(final_x2) + ")";
}

}  // namespace quadsmc::stability
