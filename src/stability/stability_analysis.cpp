#include "quadsmc/stability/stability_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <variant>

#include "quadsmc/common/enum_names.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/control/cascade_controller.hpp"
#include "quadsmc/control/reaching_laws.hpp"
#include "quadsmc/trajectory/reference.hpp"

namespace quadsmc::stability {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

bool IsSuperTwisting(ReachingLaw law) {
  return law == ReachingLaw::kSosmc || law == ReachingLaw::kAsosmc;
}

AsosmcChannel AsosmcChannelOf(const ControllerConfig& c, Axis axis) {
  AsosmcChannel ch{c.alpha[axis], c.beta[axis], c.gamma[axis], c.epsilon[axis]};
  ch.mu1_form = c.mu1_form;
  ch.mu2_form = c.mu2_form;
  ch.shape = c.mu_shape;
  return ch;
}

// The z step of the paper trajectory, when it happens after t = 0 (else it is in s0 already).
struct ZStep {
  bool present = false;
  double time = 0.0;
  double height = 0.0;
};
ZStep PaperZStep(const SimulationConfig& sim) {
  ZStep z;
  if (const auto* p = std::get_if<PaperTrajectory>(&sim.reference)) {
    if (p->step_height != 0.0 && p->step_time > 0.0 && p->step_time < sim.duration) {
      z = {true, p->step_time, p->step_height};
    }
  }
  return z;
}

}  // namespace

std::string_view ReducedSystemFormName(ReducedSystemForm f) {
  return f == ReducedSystemForm::kPaperLiteral ? "paper-literal" : "spec";
}

std::string_view FreezePointName(FreezePoint p) {
  switch (p) {
    case FreezePoint::kInitial:
      return "s0";
    case FreezePoint::kZero:
      return "|s|->0";
    case FreezePoint::kInfinity:
      return "|s|->inf";
    case FreezePoint::kStep:
      return "z step";
    case FreezePoint::kGiven:
      return "given s";
  }
  return "unknown";
}

void StabilityOptions::Validate() const {
  reduced.Validate();
  RequirePositive("stability.reaching_tolerance", reaching_tolerance);
  RequireNonNegative("stability.delta1", delta1);
}

ChannelGains FrozenChannelGains(const ControllerConfig& c, Axis axis, FreezePoint point, double s,
                                ReducedSystemForm form) {
  ChannelGains g;
  if (!IsSuperTwisting(c.law)) return g;
  g.applicable = true;
  if (c.law == ReachingLaw::kSosmc) {
    g.gains = {c.alpha[axis], c.gamma[axis]};  // docs/model.md §7: a = K21, b = K22
    return g;
  }
  // docs/model.md §8 Eq. 15: a = k1 + k2 mu1, b = k3 mu2 with (k1, k2, k3) = (alpha, beta, gamma).
  double kernel = 1.0;
  switch (point) {
    case FreezePoint::kZero:
      kernel = 1.0;
      break;
    case FreezePoint::kInfinity:
      kernel = 0.0;
      break;
    default:
      kernel = MuKernel(s, c.mu_shape);
      break;
  }
  const double eps = c.epsilon[axis];
  g.mu1 = Mu1FromKernel(kernel, eps, c.mu1_form);
  g.mu2 = Mu2FromKernel(kernel, eps, c.mu2_form);
  // docs/model.md §13 item 28: the printed Eq. 12 drops k3 from x2' (an option, not the default).
  const double k3 = form == ReducedSystemForm::kPaperLiteral ? 1.0 : c.gamma[axis];
  g.gains = {c.alpha[axis] + c.beta[axis] * g.mu1, k3 * g.mu2};
  return g;
}

std::array<double, kNumAxes> InitialSlidingValues(const SimulationConfig& sim,
                                                  const ControllerConfig& controller) {
  CascadeController ctrl(controller, sim.nominal, sim.model.yaw_input_coefficient);
  ctrl.Reset();
  ControlOutput out;
  ctrl.Evaluate(0.0, VehicleMeasurement::Of(sim.initial), SampleReference(sim.reference, 0.0),
                Vec6::Zero(), out);
  std::array<double, kNumAxes> s{};
  for (int i = 0; i < kNumAxes; ++i) s[i] = out.telemetry.sliding(i);
  return s;
}

FrozenPointReport AnalyzeFrozenPoint(const ControllerConfig& controller, Axis axis,
                                     FreezePoint point, double s, const Vec2& x0,
                                     const ChannelDerivativeBound& disturbance,
                                     const StabilityOptions& options) {
  FrozenPointReport r;
  r.point = point;
  r.s = point == FreezePoint::kZero ? 0.0 : point == FreezePoint::kInfinity ? kInf : s;
  r.gains = FrozenChannelGains(controller, axis, point, s, options.reduced_form);
  if (!r.gains.applicable) return r;
  r.lyapunov = AnalyzeFrozenGains(r.gains.gains, x0);
  r.robustness = CheckSuperTwistingRobustness(r.gains.gains, disturbance.lipschitz, options.delta1);
  if (r.lyapunov.failure == CertificateFailure::kNonFiniteGains || !options.simulate_reduced)
    return r;
  // When certified, run long enough to see an entry at T(x0) dwell in the band (converging
  // later would contradict the bound), capped by options.reduced.horizon.
  const auto& ro = options.reduced;
  const double horizon =
      r.lyapunov.convergence_time
          ? *r.lyapunov.convergence_time * (1.0 + ro.dwell_factor) + ro.min_dwell + ro.step
          : 0.0;
  static const std::vector<PerturbationTerm> kNone;
  r.reduced = SimulateFrozenSuperTwisting(r.gains.gains, x0, kNone, options.reduced, horizon);
  if (!disturbance.rate_terms.empty()) {
    // T(x0) bounds the unperturbed system only: the perturbed run gets the full horizon.
    r.reduced_perturbed =
        SimulateFrozenSuperTwisting(r.gains.gains, x0, disturbance.rate_terms, options.reduced);
  }
  const bool own_x0 =
      point == FreezePoint::kInitial || point == FreezePoint::kStep || point == FreezePoint::kGiven;
  if (controller.law == ReachingLaw::kAsosmc && own_x0) {
    const AsosmcChannel ch = AsosmcChannelOf(controller, axis);
    r.reaching_law = SimulateAsosmcReachingLaw(ch, x0, kNone, options.reduced);
    if (!disturbance.rate_terms.empty()) {
      r.reaching_law_perturbed =
          SimulateAsosmcReachingLaw(ch, x0, disturbance.rate_terms, options.reduced);
    }
  }
  return r;
}

std::array<ReachingMeasurement, kNumAxes> MeasureReachingTimes(const RunResult& run,
                                                               const SimulationConfig& sim,
                                                               const ControllerConfig& controller,
                                                               const StabilityOptions& options) {
  std::array<ReachingMeasurement, kNumAxes> out{};
  const auto& log = run.log;
  const double onset = sim.disturbance.OnsetTime();
  const double window_end = std::min(run.end_time, onset);
  const ZStep zstep = PaperZStep(sim);
  for (int i = 0; i < kNumAxes; ++i) {
    ReachingMeasurement& m = out[i];
    m.tolerance = options.reaching_tolerance;
    m.window_end = window_end;
    if (log.empty()) continue;
    // The episode starts at t = 0, or for z at the first logged row after the reference steps.
    std::size_t first = 0;
    if (i == kZ && zstep.present && zstep.time < window_end) {
      const double z_before = log.front().ref_position[2];
      while (first < log.size() &&
             (log[first].t < zstep.time || log[first].ref_position[2] == z_before)) {
        ++first;
      }
      if (first == log.size()) first = 0;
    }
    // Rows of the window: [start, onset) when the disturbance cuts it, else up to the last row.
    const bool cut = onset <= run.end_time;
    std::size_t end = first;
    while (end < log.size() && (cut ? log[end].t < window_end : log[end].t <= window_end)) ++end;
    m.start_time = log[first].t;
    m.s_start = log[first].controller[CascadeController::kSlidingColumn + i];
    m.z_start = log[first].controller[CascadeController::kIntegralColumn + i];
    const ChannelGains g = FrozenChannelGains(controller, static_cast<Axis>(i), FreezePoint::kGiven,
                                              m.s_start, options.reduced_form);
    if (g.applicable) m.bound = AnalyzeFrozenGains(g.gains, Vec2(m.s_start, m.z_start));
    if (end == first) continue;
    for (std::size_t k = first; k < end; ++k) {
      const double a = std::abs(log[k].controller[CascadeController::kSlidingColumn + i]);
      if (!m.first_reached_at && a <= m.tolerance) m.first_reached_at = log[k].t;
      if (log[k].t >= log[end - 1].t - kResidualSpan) m.residual = std::max(m.residual, a);
    }
    // Last row of the window outside the band; the reaching time is the next row's t.
    std::size_t last_out = end;
    for (std::size_t k = end; k-- > first;) {
      if (!(std::abs(log[k].controller[CascadeController::kSlidingColumn + i]) <= m.tolerance)) {
        last_out = k;
        break;
      }
    }
    if (last_out == end) {
      m.reached_at = log[first].t;
    } else if (last_out + 1 < end) {
      m.reached_at = log[last_out + 1].t;
    }
    if (m.reached_at) m.elapsed = *m.reached_at - m.start_time;
  }
  return out;
}

StabilityReport AnalyzeStability(const SimulationConfig& sim,
                                 const std::vector<AnyControllerConfig>& controllers,
                                 const StabilityOptions& options) {
  sim.Validate();
  options.Validate();
  for (const auto& c : controllers) ValidateController(c);

  StabilityReport report;
  report.options = options;
  report.notes = {
      "T(x0) = 2 V^{1/2}(x0)/sigma is the Moreno-Osorio bound of the reduced system with the "
      "gains frozen at the stated point: a nominal, conservative estimate (docs/model.md §8 item "
      "7).",
      "For ASOSMC, mu1 and mu2 vary with s, so A, P and Q are not constant and a frozen-gain "
      "certificate is not a proof for the closed loop (docs/model.md §8 item 2).",
      "The analysis is continuous-time and assumes the equivalent control of Eq. 8 cancels the "
      "model exactly (s' = R + d); the closed-loop run uses the scenario's controller timing "
      "(sampled or continuous), plant and desired-angle derivative estimates, which the analysis "
      "does not cover.",
      "L is the bound on |d'| between jumps; a jump of d is a jump of x2 = z + d, i.e. a new "
      "initial condition, from which the STA converges again when its conditions hold.",
      "Closed-loop reaching times are measured up to the disturbance onset (or the end of the "
      "run); for z of the paper trajectory, from the reference step.",
  };

  const ZStep zstep = PaperZStep(sim);
  std::array<ChannelDerivativeBound, kNumAxes> bounds;
  for (int i = 0; i < kNumAxes; ++i) {
    bounds[i] = DisturbanceDerivativeBound(sim.disturbance, static_cast<Axis>(i),
                                           sim.model.disturbance_mode, sim.nominal, sim.duration);
  }

  for (const AnyControllerConfig& any : controllers) {
    ControllerReport cr;
    cr.name = ControllerName(any);
    const auto* smc = std::get_if<ControllerConfig>(&any);
    if (smc == nullptr) {
      cr.label = std::string(ControllerKindName(any));
      cr.not_applicable_reason = "not applicable: " + cr.label +
                                 " is not a sliding-mode controller; docs/model.md §8's "
                                 "analysis is of the sliding-mode cascade";
      report.controllers.push_back(std::move(cr));
      continue;
    }
    const ControllerConfig& c = *smc;
    cr.law = c.law;
    cr.label = std::string(ReachingLawName(c.law));
    cr.applicable = IsSuperTwisting(c.law);
    if (!cr.applicable) {
      cr.not_applicable_reason = "not applicable: " + std::string(ReachingLawName(c.law)) +
                                 " is a first-order switching law, not a super-twisting "
                                 "algorithm; docs/model.md §8's "
                                 "Lyapunov analysis does not apply";
      cr.switching = AnalyzeSwitchingLaw(c, InitialSlidingValues(sim, c), bounds);
      report.controllers.push_back(std::move(cr));
      continue;
    }
    const auto s0 = InitialSlidingValues(sim, c);
    std::optional<RunResult> run;
    if (options.run_closed_loop) {
      SimulationConfig logged = sim;
      logged.keep_log = true;
      logged.log_every = 1;
      run = Simulate(logged, c);
      cr.run_status = run->Describe();
    }
    std::array<ReachingMeasurement, kNumAxes> reaching{};
    if (run) reaching = MeasureReachingTimes(*run, sim, c, options);

    for (int i = 0; i < kNumAxes; ++i) {
      const auto axis = static_cast<Axis>(i);
      ChannelReport ch;
      ch.axis = axis;
      ch.s0 = s0[i];
      ch.disturbance = bounds[i];
      const Vec2 x0(s0[i], 0.0);  // docs/model.md §11: integral states start at 0
      for (FreezePoint p : {FreezePoint::kInitial, FreezePoint::kZero, FreezePoint::kInfinity}) {
        // SOSMC's gains do not depend on s: the limits repeat the s0 point, so reuse its runs.
        const ChannelGains g = FrozenChannelGains(c, axis, p, s0[i], options.reduced_form);
        if (p != FreezePoint::kInitial && g.gains.a == ch.points.front().gains.gains.a &&
            g.gains.b == ch.points.front().gains.gains.b && g.mu1 == ch.points.front().gains.mu1 &&
            g.mu2 == ch.points.front().gains.mu2) {
          FrozenPointReport copy = ch.points.front();
          copy.point = p;
          copy.s = p == FreezePoint::kZero ? 0.0 : kInf;
          copy.reaching_law.reset();
          copy.reaching_law_perturbed.reset();
          ch.points.push_back(std::move(copy));
          continue;
        }
        ch.points.push_back(AnalyzeFrozenPoint(c, axis, p, s0[i], x0, bounds[i], options));
      }
      if (axis == kZ && zstep.present) {
        // docs/model.md §8 item 7: z after the step, from rest at the pre-step reference, e = -H,
        // e' = 0.
        const double s_step = -c.surface_slope[kZ] * zstep.height;
        ch.points.push_back(AnalyzeFrozenPoint(c, axis, FreezePoint::kStep, s_step,
                                               Vec2(s_step, 0.0), bounds[i], options));
      }
      if (run) ch.closed_loop = reaching[i];
      cr.channels.push_back(std::move(ch));
    }

    // Plain statements where the analysis does not apply (docs/model.md §8 items 1-3).
    for (const auto& ch : cr.channels) {
      const auto& dist = ch.disturbance;
      const auto& first = ch.points.front();
      if (dist.active && !first.robustness.necessary_met) {
        cr.statements.push_back(
            std::string(kAxisNames[ch.axis]) + ": integral gain b = " + Num(first.gains.gains.b) +
            " at s0 does not exceed L = " + Num(dist.lipschitz) +
            ": the STA cannot hold s = 0 against this disturbance (necessary condition fails).");
      }
    }
    if (c.law == ReachingLaw::kSosmc) {
      cr.statements.push_back(
          "SOSMC is the plain super-twisting algorithm: its gains are constant, so the frozen-gain "
          "certificate is the Moreno-Osorio result itself for the reduced channel without "
          "disturbance (s' = R, d = 0); with the disturbance, only the channels that meet the "
          "Moreno-Osorio condition (MO met) are certified.");
    } else {
      const bool b_vanishes =
          std::any_of(cr.channels.begin(), cr.channels.end(), [](const auto& ch) {
            return ch.points[1].gains.gains.b == 0.0;  // points[1] is |s| -> 0
          });
      if (b_vanishes) {
        cr.statements.push_back(
            "mu2(0) = 0 (mu2 form '" + std::string(EnumName(c.mu2_form)) +
            "'): as |s| -> 0, b = gamma mu2 -> 0, so A has an eigenvalue 0 (not Hurwitz), Q is "
            "singular and sigma = 0: no finite-time certificate near the surface, and the "
            "robustness condition b > L fails there for any L > 0 (docs/model.md §8 item 3).");
      }
      if (options.reduced_form == ReducedSystemForm::kPaperLiteral) {
        cr.statements.push_back(
            "Reduced system as printed (Eq. 12, b = mu2 without the integral gain gamma): "
            "docs/model.md §8 "
            "reads the missing k3 as a typo; these certificates are for the literal equation.");
      }
      cr.statements.push_back(
          "The paper's reduced system Eq. 12 is not equivalent to its reaching law Eq. 11: it "
          "replaces the linear term beta mu1(s) s by beta mu1 |s|^{1/2} sgn(s), an STA with a "
          "larger square-root gain (docs/model.md §8 item 1). The certificate is for that system; "
          "the "
          "'reaching law' rows integrate Eq. 11 itself.");
    }
    report.controllers.push_back(std::move(cr));
  }
  return report;
}

}  // namespace quadsmc::stability
