#include "stability_command.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "quadsmc/integration/explicit_rk.hpp"

namespace quadsmc::cli {

namespace {

using nlohmann::json;
using stability::ChannelReport;
using stability::ConvergenceMeasurement;
using stability::FrozenGainAnalysis;
using stability::FrozenPointReport;
using stability::Mat2;

// ---------------------------------------------------------------- text

std::string G(double v, int precision = 4) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

std::string Pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s + ' ';
}

std::string YesNo(bool b) { return b ? "yes" : "no"; }

std::string EigText(const FrozenGainAnalysis& l) {
  const auto& e = l.eigenvalues_a;
  if (e[0].imag() != 0.0) return G(e[0].real(), 3) + "+-" + G(std::abs(e[0].imag()), 3) + "i";
  return G(e[0].real(), 3) + "," + G(e[1].real(), 3);
}

std::string TimeText(const FrozenGainAnalysis& l) {
  if (l.certified()) return G(*l.convergence_time, 5);
  return "none: " + std::string(stability::CertificateFailureName(l.failure));
}

std::string MeasureText(const ConvergenceMeasurement& m) {
  if (m.converged) return G(m.time, 4) + " s";
  return "not in " + G(m.simulated, 4) + " s";
}

std::string OptMeasureText(const std::optional<ConvergenceMeasurement>& m) {
  return m ? MeasureText(*m) : "-";
}

std::string PointS(const FrozenPointReport& p) {
  if (p.point == stability::FreezePoint::kZero) return "0";
  if (p.point == stability::FreezePoint::kInfinity) return "inf";
  return G(p.s, 5);
}

// ---------------------------------------------------------------- summary

/// One channel in words: what is proven without the disturbance, what with it, what the closed
/// loop did. Each certificate's assumption is named in its own cell, so that a bound proven for
/// d = 0 cannot be read as a guarantee against the scenario's disturbance.
struct ChannelSummary {
  std::string channel;  ///< "x", or "z step" when the gains are frozen at the z step
  bool nominal_proven = false;
  std::optional<double> nominal_time;  ///< T(x0) of the frozen-gain certificate, when there is one
  std::string nominal;                 ///< d = 0
  bool perturbed_proven = false;
  std::string perturbed;    ///< |d'| <= L between the jumps of d
  std::string closed_loop;  ///< measured, not proven
};

/// The point a channel is summarised at: the z step where there is one (the z channel starts on
/// its surface, the step is what it has to reach), else s0.
const FrozenPointReport& SummaryPoint(const ChannelReport& ch) {
  for (const auto& p : ch.points)
    if (p.point == stability::FreezePoint::kStep) return p;
  return ch.points.front();
}

const FrozenPointReport* ZeroPoint(const ChannelReport& ch) {
  for (const auto& p : ch.points)
    if (p.point == stability::FreezePoint::kZero) return &p;
  return nullptr;
}

ChannelSummary SummarizeChannel(const ChannelReport& ch, ReachingLaw law) {
  ChannelSummary out;
  const FrozenPointReport& p = SummaryPoint(ch);
  const FrozenPointReport* zero = ZeroPoint(ch);
  const bool step = p.point == stability::FreezePoint::kStep;
  out.channel = std::string(kAxisNames[ch.axis]) + (step ? " step" : "");
  const std::string at = step ? "at step" : "at s0";
  // ASOSMC's gains vary with s: a frozen-gain certificate is not a proof for it (docs/model.md §8
  // item 2), and near s = 0 its integral gain vanishes (item 3).
  const bool constant_gains = law == ReachingLaw::kSosmc;
  const auto& l = p.lyapunov;
  if (!l.certified()) {
    out.nominal = "none " + at + ": " + std::string(stability::CertificateFailureName(l.failure));
  } else {
    out.nominal_time = *l.convergence_time;
    if (!constant_gains) {
      out.nominal = "not proven: frozen " + at + ", T = " + G(*l.convergence_time) + " s";
    } else {
      out.nominal_proven = true;
      out.nominal = *l.convergence_time == 0.0
                        ? "proven: starts on s = 0 (T = 0)"
                        : "proven: s = 0 by T = " + G(*l.convergence_time) + " s (conservative)";
    }
  }
  const auto& r = p.robustness;
  const std::string b = "b = " + G(p.gains.gains.b, 3);
  if (!ch.disturbance.active) {
    out.perturbed_proven = out.nominal_proven;
    out.perturbed = "no disturbance on this channel";
  } else if (!r.necessary_met) {
    out.perturbed = "cannot hold s = 0: " + b + " <= L = " + G(r.lipschitz, 3);
  } else if (!r.sufficient_met) {
    out.perturbed = "not proven: " + b + " < " + G(r.k2_required, 3) + " (MO)";
  } else if (!constant_gains) {
    const bool vanishes = zero != nullptr && !zero->robustness.necessary_met;
    out.perturbed = "not proven: MO met " + at + (vanishes ? ", b -> 0 at s = 0" : "");
  } else {
    out.perturbed_proven = out.nominal_proven;
    out.perturbed = "proven: " + b + " > " + G(r.k2_required, 3) + " (MO)";
  }
  if (!ch.closed_loop) {
    out.closed_loop = "not flown";
  } else if (const auto& c = *ch.closed_loop; !c.first_reached_at) {
    out.closed_loop = "never, to " + G(c.window_end) + " s";
  } else {
    out.closed_loop =
        (c.start_time == 0.0 ? "first at " + G(*c.first_reached_at) + " s"
                             : "first " + G(*c.first_reached_at - c.start_time) + " s after it") +
        ", " + (c.reached_at ? "held from " + G(*c.reached_at) + " s" : "not held");
  }
  return out;
}

void WriteSummary(const stability::StabilityReport& report, std::ostream& out) {
  out << "Summary: three separate questions, each under its own assumption (details below).\n"
         "  d = 0        the reduced channel s' = R with NO disturbance: is s = 0 reached, and by "
         "when (T)?\n"
         "  |d'| <= L    the same WITH the scenario's disturbance between its jumps: can s = 0 be "
         "held?\n"
         "  closed loop  the scenario flown: when |s| <= "
      << G(report.options.reaching_tolerance)
      << " was first reached and from when it held\n"
         "               (up to the disturbance onset; measured, not proven).\n"
         "  'proven' is a Lyapunov certificate; it needs constant gains (SOSMC). A bound proven "
         "for d = 0\n"
         "  says nothing about the disturbed case. ASOSMC's gains vary with s, and near s = 0 its "
         "integral\n"
         "  gain vanishes: its frozen-gain T is no proof (docs/model.md §8 items 2-3).\n\n";
  out << "  " << Pad("controller", 10) << Pad("channel", 7) << Pad("d = 0", 44)
      << Pad("|d'| <= L", 44) << "closed loop\n";
  for (const auto& c : report.controllers) {
    if (!c.applicable) {
      out << "  " << Pad(c.name, 10) << Pad("-", 7) << "not applicable (" << ReachingLawName(c.law)
          << " is not a super-twisting law)\n";
      continue;
    }
    for (const auto& ch : c.channels) {
      const ChannelSummary s = SummarizeChannel(ch, c.law);
      out << "  " << Pad(c.name, 10) << Pad(s.channel, 7) << Pad(s.nominal, 44)
          << Pad(s.perturbed, 44) << s.closed_loop << "\n";
    }
  }
  out << "\nDetails. T(x0) and 'reduced' are the d = 0 case (a reduced run shorter than T cannot "
         "contradict\nT); 'k2>L', 'MO met', 'reduced+d'' and 'Eq.11+d'' are the |d'| <= L case "
         "(docs/stability.md).\n";
}

void WriteChannelTables(const ChannelReport& ch, std::ostream& out) {
  out << "  channel " << kAxisNames[ch.axis] << ": s0 = " << G(ch.s0, 6)
      << "; disturbance: " << ch.disturbance.Describe() << "\n";
  out << "    " << Pad("frozen at", 9) << Pad("s", 9) << Pad("mu1", 7) << Pad("mu2", 7)
      << Pad("a", 9) << Pad("b", 9) << Pad("eig(A)", 17) << Pad("Hurw", 4) << Pad("P>0", 3)
      << Pad("Q>0", 3) << Pad("lmin(P)", 9) << Pad("lmax(P)", 9) << Pad("lmin(Q)", 9)
      << Pad("lmax(Q)", 9) << Pad("sigma", 9) << Pad("V(x0)", 9) << Pad("ALE res", 8)
      << "T(x0) [s]\n";
  for (const auto& p : ch.points) {
    const auto& l = p.lyapunov;
    out << "    " << Pad(std::string(stability::FreezePointName(p.point)), 9) << Pad(PointS(p), 9)
        << Pad(G(p.gains.mu1), 7) << Pad(G(p.gains.mu2), 7) << Pad(G(p.gains.gains.a, 5), 9)
        << Pad(G(p.gains.gains.b, 5), 9) << Pad(EigText(l), 17) << Pad(YesNo(l.hurwitz), 4)
        << Pad(YesNo(l.p_positive_definite), 3) << Pad(YesNo(l.q_positive_definite), 3)
        << Pad(G(l.lambda_min_p), 9) << Pad(G(l.lambda_max_p), 9) << Pad(G(l.lambda_min_q), 9)
        << Pad(G(l.lambda_max_q), 9) << Pad(G(l.sigma), 9) << Pad(G(l.v0, 5), 9)
        << Pad(l.numerical.solved ? G(l.numerical.relative_residual, 2) : "singular", 8)
        << TimeText(l) << "\n";
  }
  out << "    " << Pad("frozen at", 9) << Pad("L", 8) << Pad("k2>L", 5) << Pad("MO k2 >", 9)
      << Pad("MO met", 6) << Pad("reduced", 16) << Pad("reduced+d'", 16) << Pad("Eq.11", 16)
      << "Eq.11+d'\n";
  for (const auto& p : ch.points) {
    const auto& r = p.robustness;
    out << "    " << Pad(std::string(stability::FreezePointName(p.point)), 9)
        << Pad(G(r.lipschitz), 8) << Pad(YesNo(r.necessary_met), 5) << Pad(G(r.k2_required), 9)
        << Pad(YesNo(r.sufficient_met), 6) << Pad(MeasureText(p.reduced), 16)
        << Pad(OptMeasureText(p.reduced_perturbed), 16) << Pad(OptMeasureText(p.reaching_law), 16)
        << OptMeasureText(p.reaching_law_perturbed) << "\n";
  }
  if (ch.closed_loop) {
    const auto& c = *ch.closed_loop;
    out << "    closed loop: from t = " << G(c.start_time, 6) << " s (s = " << G(c.s_start, 5)
        << ", z = " << G(c.z_start, 5) << ") to t = " << G(c.window_end, 6) << " s: ";
    out << "max |s| over its last " << G(stability::kResidualSpan) << " s = " << G(c.residual, 3)
        << "; |s| <= " << G(c.tolerance);
    if (c.first_reached_at) {
      out << " first at t = " << G(*c.first_reached_at, 6) << " s";
    } else {
      out << " never";
    }
    if (c.reached_at) {
      out << ", for good from t = " << G(*c.reached_at, 6) << " s (" << G(*c.elapsed, 5)
          << " s after start)";
    } else {
      out << ", not for good";
    }
    out << "; bound (gains frozen at the start): " << c.bound.Describe() << "\n";
  }
}

// ---------------------------------------------------------------- JSON

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json MatJson(const Mat2& m) {
  return json::array(
      {json::array({Num(m(0, 0)), Num(m(0, 1))}), json::array({Num(m(1, 0)), Num(m(1, 1))})});
}

json LyapunovJson(const FrozenGainAnalysis& l) {
  json eig = json::array();
  for (const auto& e : l.eigenvalues_a)
    eig.push_back({{"re", Num(e.real())}, {"im", Num(e.imag())}});
  return {
      {"a", Num(l.gains.a)},
      {"b", Num(l.gains.b)},
      {"x0", json::array({Num(l.x0(0)), Num(l.x0(1))})},
      {"A", MatJson(l.a)},
      {"P", MatJson(l.p)},
      {"Q", MatJson(l.q)},
      {"P_numerical", l.numerical.solved ? MatJson(l.numerical.p) : json(nullptr)},
      {"ale_relative_residual",
       l.numerical.solved ? Num(l.numerical.relative_residual) : json(nullptr)},
      {"P_mismatch", Num(l.p_mismatch)},
      {"Q_mismatch", Num(l.q_mismatch)},
      {"eigenvalues_A", eig},
      {"hurwitz", l.hurwitz},
      {"P_positive_definite", l.p_positive_definite},
      {"Q_positive_definite", l.q_positive_definite},
      {"lambda_min_P", Num(l.lambda_min_p)},
      {"lambda_max_P", Num(l.lambda_max_p)},
      {"lambda_min_Q", Num(l.lambda_min_q)},
      {"lambda_max_Q", Num(l.lambda_max_q)},
      {"sigma", Num(l.sigma)},
      {"V0", Num(l.v0)},
      {"certificate",
       {{"status", l.certified() ? "finite_time" : "no_finite_time_certificate"},
        {"reason", std::string(stability::CertificateFailureName(l.failure))},
        {"text", l.Describe()},
        {"T", l.convergence_time ? Num(*l.convergence_time) : json(nullptr)}}},
  };
}

json MeasureJson(const ConvergenceMeasurement& m) {
  return {{"converged", m.converged},
          {"time", m.converged ? Num(m.time) : json(nullptr)},
          {"simulated", Num(m.simulated)},
          {"horizon", Num(m.horizon)},
          {"step", Num(m.step)},
          {"tolerance_x1", Num(m.tolerance_x1)},
          {"tolerance_x2", Num(m.tolerance_x2)},
          {"final_x1", Num(m.final_x1)},
          {"final_x2", Num(m.final_x2)},
          {"perturbation_bound", Num(m.perturbation_bound)},
          {"steps", m.steps}};
}

json OptMeasureJson(const std::optional<ConvergenceMeasurement>& m) {
  return m ? MeasureJson(*m) : json(nullptr);
}

json PointJson(const FrozenPointReport& p) {
  const auto& r = p.robustness;
  return {{"point", std::string(stability::FreezePointName(p.point))},
          {"s", Num(p.s)},
          {"mu1", Num(p.gains.mu1)},
          {"mu2", Num(p.gains.mu2)},
          {"lyapunov", LyapunovJson(p.lyapunov)},
          {"robustness",
           {{"L", Num(r.lipschitz)},
            {"delta1", Num(r.delta1)},
            {"necessary_k2_gt_L", r.necessary_met},
            {"moreno_osorio_k2_required", Num(r.k2_required)},
            {"moreno_osorio_met", r.sufficient_met}}},
          {"reduced", MeasureJson(p.reduced)},
          {"reduced_perturbed", OptMeasureJson(p.reduced_perturbed)},
          {"reaching_law", OptMeasureJson(p.reaching_law)},
          {"reaching_law_perturbed", OptMeasureJson(p.reaching_law_perturbed)}};
}

json ChannelJson(const ChannelReport& ch, ReachingLaw law) {
  json jumps = json::array();
  for (const auto& j : ch.disturbance.jumps)
    jumps.push_back({{"time", j.time}, {"change", j.change}});
  json points = json::array();
  for (const auto& p : ch.points) points.push_back(PointJson(p));
  json out = {{"axis", kAxisNames[ch.axis]},
              {"s0", Num(ch.s0)},
              {"disturbance",
               {{"active", ch.disturbance.active},
                {"onset", Num(ch.disturbance.onset)},
                {"L", Num(ch.disturbance.lipschitz)},
                {"divisor", Num(ch.disturbance.divisor)},
                {"jumps", jumps},
                {"text", ch.disturbance.Describe()}}},
              {"points", points},
              {"closed_loop", nullptr}};
  const ChannelSummary summary = SummarizeChannel(ch, law);
  out["summary"] = {
      {"channel", summary.channel},
      {"without_disturbance",
       {{"proven", summary.nominal_proven},
        {"T", summary.nominal_time ? Num(*summary.nominal_time) : json(nullptr)},
        {"text", summary.nominal}}},
      {"with_disturbance", {{"proven", summary.perturbed_proven}, {"text", summary.perturbed}}},
      {"closed_loop", summary.closed_loop}};
  if (ch.closed_loop) {
    const auto& c = *ch.closed_loop;
    out["closed_loop"] = {
        {"start_time", Num(c.start_time)},
        {"window_end", Num(c.window_end)},
        {"s_start", Num(c.s_start)},
        {"z_start", Num(c.z_start)},
        {"tolerance", Num(c.tolerance)},
        {"residual", Num(c.residual)},
        {"first_reached_at", c.first_reached_at ? Num(*c.first_reached_at) : json(nullptr)},
        {"reached_at", c.reached_at ? Num(*c.reached_at) : json(nullptr)},
        {"elapsed", c.elapsed ? Num(*c.elapsed) : json(nullptr)},
        {"bound", LyapunovJson(c.bound)}};
  }
  return out;
}

json SwitchingJson(const std::vector<stability::SwitchingChannelReport>& channels) {
  json out = json::array();
  auto opt = [](const std::optional<double>& v) { return v ? Num(*v) : json(nullptr); };
  for (const auto& r : channels)
    out.push_back({{"axis", kAxisNames[r.axis]},
                   {"K", Num(r.gain)},
                   {"D", Num(r.disturbance_bound)},
                   {"reaching_condition", r.reaching_condition},
                   {"reaching_time_bound", opt(r.reaching_time_bound)},
                   {"ultimate_bound", opt(r.ultimate_bound)},
                   {"sliding_time_per_unit_error", opt(r.sliding_time_per_unit_error)}});
  return out;
}

}  // namespace

void WriteStabilityText(const stability::StabilityReport& report, std::ostream& out) {
  out << "quadsmc stability: super-twisting reduced system with frozen gains "
         "(docs/model.md §8; Moreno-Osorio 2008/2012)\n";
  out << "\n";
  WriteSummary(report, out);
  out << "\n";
  for (const auto& n : report.notes) out << "  note: " << n << "\n";
  for (const auto& c : report.controllers) {
    out << "\n== controller " << c.name << " (" << c.label << ") ==\n";
    if (!c.applicable) {
      out << "  " << c.not_applicable_reason << "\n";
      if (!c.switching.empty()) out << "  its own guarantees (docs/baselines.md), per channel:\n";
      for (const auto& sw : c.switching)
        out << "    " << stability::DescribeSwitchingChannel(sw, c.law) << "\n";
      continue;
    }
    if (c.run_status) out << "  closed-loop run: " << *c.run_status << "\n";
    for (const auto& ch : c.channels) WriteChannelTables(ch, out);
    for (const auto& s : c.statements) out << "  * " << s << "\n";
  }
}

void WriteStabilityJson(const stability::StabilityReport& report, std::ostream& out) {
  json controllers = json::array();
  for (const auto& c : report.controllers) {
    json channels = json::array();
    for (const auto& ch : c.channels) channels.push_back(ChannelJson(ch, c.law));
    controllers.push_back(
        {{"name", c.name},
         {"law", c.label},
         {"applicable", c.applicable},
         {"not_applicable_reason", c.applicable ? json(nullptr) : json(c.not_applicable_reason)},
         {"run_status", c.run_status ? json(*c.run_status) : json(nullptr)},
         {"statements", c.statements},
         {"switching", SwitchingJson(c.switching)},
         {"channels", channels}});
  }
  const stability::StabilityOptions& o = report.options;
  const json settings = {
      {"horizon", Num(o.reduced.horizon)},
      {"step", Num(o.reduced.step)},
      {"min_step", Num(o.reduced.min_step)},
      {"max_steps", Num(o.reduced.max_steps)},
      {"integrator", std::string(IntegratorName(o.reduced.integrator))},
      {"tolerance_x1", Num(o.reduced.tolerance_x1)},
      {"tolerance_x2", Num(o.reduced.tolerance_x2)},
      {"min_dwell", Num(o.reduced.min_dwell)},
      {"dwell_factor", Num(o.reduced.dwell_factor)},
      {"reaching_tolerance", Num(o.reaching_tolerance)},
      {"delta1", Num(o.delta1)},
      {"reduced_form", std::string(stability::ReducedSystemFormName(o.reduced_form))},
      {"closed_loop", o.run_closed_loop}};
  const json doc = {{"analysis", "stability"},
                    {"spec", "docs/model.md §8, §13 item 28"},
                    {"settings", settings},
                    {"notes", report.notes},
                    {"controllers", controllers}};
  out << doc.dump(2) << "\n";
}

int RunStabilityCommand(const quadsmc::SimulationConfig& sim,
                        const std::vector<quadsmc::AnyControllerConfig>& controllers,
                        bool json_output, std::ostream& out,
                        const stability::StabilityOptions& options) {
  const stability::StabilityReport report = stability::AnalyzeStability(sim, controllers, options);
  if (json_output) {
    WriteStabilityJson(report, out);
  } else {
    WriteStabilityText(report, out);
  }
  return 0;
}

}  // namespace quadsmc::cli
