// `quadsmc stability`: options and command (docs/stability.md, "Options").
#include "stability_cli.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ostream>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/scenario/number_domain.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "run_command.hpp"
#include "stability_command.hpp"

namespace quadsmc::cli {
namespace {

/// The values of --reduced-form, spelled by stability::ReducedSystemFormName.
constexpr std::array kReducedForms = {stability::ReducedSystemForm::kSpec,
                                      stability::ReducedSystemForm::kPaperLiteral};

/// Accepts the text of a number in `range`; the message CLI11 prints after "--option: " names
/// the value and the range.
CLI::Validator NumberIn(scenario::NumberDomain range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(begin, &end);
        const bool parsed = end != begin && *end == '\0';
        if (parsed && errno != ERANGE && range.Contains(v)) return "";
        return "value " + text + ": must be " + (parsed ? "" : "a number, ") + range.Describe();
      },
      range.Describe());
}

/// One numeric setting of the analysis: its option, what it means, where it goes, its range.
struct NumberOption {
  const char* flag;
  const char* help;
  double stability::StabilityOptions::*outer = nullptr;          ///< a StabilityOptions field, or
  double stability::ReducedSimulationOptions::*inner = nullptr;  ///< one of its `reduced`
  /// The library's own limits (ReducedSimulationOptions, StabilityOptions::Validate).
  scenario::NumberDomain range;
};

const std::vector<NumberOption>& NumberOptions() {
  using S = stability::StabilityOptions;
  using R = stability::ReducedSimulationOptions;
  using D = scenario::NumberDomain;
  constexpr D kPositive{D::kPositive}, kNonNegative{D::kNonNegative};
  static const std::vector<NumberOption> options = {
      {"--horizon", "longest time a reduced-system run is integrated [s]", nullptr, &R::horizon,
       kPositive},
      {"--step",
       "largest step of the reduced-system runs [s] (made smaller until the discretisation "
       "chattering fits the tolerances)",
       nullptr, &R::step, kPositive},
      {"--min-step", "smallest step that refinement may choose [s] (at most --step)", nullptr,
       &R::min_step, kPositive},
      {"--max-steps", "steps a reduced run may take: the step is at least horizon / max-steps",
       nullptr, &R::max_steps, D{D::kClosed, 1.0, 2e9}},
      {"--tolerance-x1", "convergence band |x1| = |s| <= tol [units of s]", nullptr,
       &R::tolerance_x1, kPositive},
      {"--tolerance-x2", "convergence band |x2| <= tol [units of s per second]", nullptr,
       &R::tolerance_x2, kPositive},
      {"--min-dwell",
       "converged once in the band for max(min-dwell, dwell-factor * entry time) [s]", nullptr,
       &R::min_dwell, kNonNegative},
      {"--dwell-factor", "see --min-dwell", nullptr, &R::dwell_factor, kNonNegative},
      {"--reaching-tolerance", "|s_i| band of the closed-loop reaching times [units of s]",
       &S::reaching_tolerance, nullptr, kPositive},
      {"--delta1", "Moreno-Osorio state-dependent perturbation bound |rho1| <= delta1 |x1|^(1/2)",
       &S::delta1, nullptr, kNonNegative},
  };
  return options;
}

}  // namespace

CLI::App* AddStabilityCommand(CLI::App& app, StabilityCommandOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "stability",
      "Stability analysis of the scenario's controllers (docs/model.md §8, docs/stability.md).");
  cmd->add_option("FILE", o.file, "scenario file")->required();
  cmd->add_option("-s,--set", o.overrides, "override a scenario key: key.path=value");
  for (const NumberOption& n : NumberOptions()) {
    double& target = n.outer != nullptr ? o.analysis.*n.outer : o.analysis.reduced.*n.inner;
    cmd->add_option(n.flag, target, std::string(n.help) + " (default " + FormatDouble(target) + ")")
        ->check(NumberIn(n.range));
  }
  std::vector<std::string> integrators;
  for (const auto& e : scenario::EnumTable<IntegratorKind>()) integrators.emplace_back(e.name);
  o.integrator = std::string(scenario::EnumName(o.analysis.reduced.integrator));
  cmd->add_option("--integrator", o.integrator, "integrator of the reduced-system runs")
      ->capture_default_str()
      ->check(CLI::IsMember(integrators));
  std::vector<std::string> reduced_forms;
  for (const auto f : kReducedForms)
    reduced_forms.emplace_back(stability::ReducedSystemFormName(f));
  o.reduced_form = std::string(stability::ReducedSystemFormName(o.analysis.reduced_form));
  cmd->add_option("--reduced-form", o.reduced_form,
                  "reduced system of the ASOSMC certificate: spec (b = k3 mu2) or paper-literal "
                  "(b = mu2, Eq. 12 as printed; docs/model.md §13 item 28)")
      ->capture_default_str()
      ->check(CLI::IsMember(reduced_forms));
  cmd->add_flag("--no-closed-loop", o.no_closed_loop,
                "skip the closed-loop runs and their reaching times");
  cmd->footer(
      "Exit codes: 0 the analysis was written; 2 usage or scenario error (an option outside its "
      "range, for instance); 1 anything else.");
  return cmd;
}

int StabilityCommand(const StabilityCommandOptions& o, std::ostream& out, std::ostream& err) {
  stability::StabilityOptions analysis = o.analysis;
  const auto& r = analysis.reduced;
  if (r.min_step > r.step) {
    err << "quadsmc: stability: --min-step = " << FormatDouble(r.min_step)
        << ": must be <= --step (" << FormatDouble(r.step) << ")\n";
    return kExitUsage;
  }
  analysis.run_closed_loop = analysis.run_closed_loop && !o.no_closed_loop;
  analysis.reduced.integrator = *scenario::EnumFromName<IntegratorKind>(o.integrator);
  for (const auto f : kReducedForms)
    if (o.reduced_form == stability::ReducedSystemFormName(f)) analysis.reduced_form = f;
  try {
    const scenario::Scenario s = scenario::LoadScenario(o.file, o.overrides);
    return RunStabilityCommand(s.simulation, s.controllers, o.json, out, analysis);
  } catch (const scenario::ScenarioError& e) {
    err << "quadsmc: " << e.what() << "\n";
    return kExitUsage;
  } catch (const ValidationError& e) {
    err << "quadsmc: " << o.file << ": error: " << e.what() << "\n";
    return kExitUsage;
  }
}

}  // namespace quadsmc::cli
