// The [tune] table: its names, its reader and its canonical text (docs/tuning.md).
#include "quadsmc/tune/spec.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/sweep/results.hpp"
#include "quadsmc/sweep/spec.hpp"
#include "quadsmc/tune/optimizer.hpp"
#include "scenario/strict_reader.hpp"

namespace quadsmc {

template <>
std::span<const EnumEntry<tune::GainScale>> EnumTable() {
  static constexpr std::array<EnumEntry<tune::GainScale>, 2> kTable = {{
      {tune::GainScale::kLinear, "linear", "gain = min + u (max - min)"},
      {tune::GainScale::kLog, "log", "gain = min (max/min)^u: equal steps in orders of magnitude"},
  }};
  return kTable;
}

template <>
std::span<const EnumEntry<tune::Algorithm>> EnumTable() {
  static constexpr std::array<EnumEntry<tune::Algorithm>, 5> kTable = {{
      {tune::Algorithm::kCmaes, "cmaes", "pagmo CMA-ES: global, derivative-free (default)"},
      {tune::Algorithm::kPso, "pso", "pagmo generational particle swarm, flown in batches"},
      {tune::Algorithm::kCobyla, "cobyla", "NLopt COBYLA: local, derivative-free"},
      {tune::Algorithm::kBobyqa, "bobyqa", "NLopt BOBYQA: local, quadratic models (2+ gains)"},
      {tune::Algorithm::kNelderMead, "neldermead", "NLopt Nelder-Mead simplex: local"},
  }};
  return kTable;
}

template <>
std::span<const EnumEntry<tune::Statistic>> EnumTable() {
  static constexpr std::array<EnumEntry<tune::Statistic>, 3> kTable = {{
      {tune::Statistic::kMean, "mean", "the mean cost over the samples"},
      {tune::Statistic::kQuantile, "quantile", "the `level` quantile of the samples' costs"},
      {tune::Statistic::kCvar, "cvar", "the mean of the worst (1 - level) share of the costs"},
  }};
  return kTable;
}

template <>
std::span<const EnumEntry<tune::Constraint>> EnumTable() {
  static constexpr std::array<EnumEntry<tune::Constraint>, 3> kTable = {{
      {tune::Constraint::kSuperTwistingRobustness, "super_twisting_robustness",
       "Moreno-Osorio's sufficient condition on every channel (quadsmc stability)"},
      {tune::Constraint::kLyapunovPositiveDefinite, "lyapunov_positive_definite",
       "P of docs/model.md §8 positive definite on every channel"},
      {tune::Constraint::kFiniteTimeBound, "finite_time_bound",
       "the certified reaching time T(x0) of every channel at most tune.max_reaching_time"},
  }};
  return kTable;
}

}  // namespace quadsmc

namespace quadsmc::tune {
namespace {

using Reader = scenario::detail::StrictReader;
using scenario::ScenarioError;
using sweep::TomlFloatText;

constexpr std::string_view kControllersPrefix = "controllers.";

Reader TuneReader(const toml::table& t, std::string path, std::string_view source) {
  return Reader(t, std::move(path), source, scenario::detail::MessageForm::kSweep);
}

/// Tries `key = value` on a copy of the effective scenario; a complaint of the scenario library
/// becomes an error at field `field` of the gain entry.
void TryBound(const toml::table& effective, const Reader& r, std::string_view field,
              const std::string& key, double value) {
  try {
    toml::table t = effective;
    scenario::ApplyOverride(t, key, TomlFloatText(value));
    (void)scenario::ScenarioFromTable(t, r.source());
  } catch (const ScenarioError& e) {
    std::string detail = e.what();
    const std::size_t at = detail.find("error: ");
    if (at != std::string::npos) detail = detail.substr(at + 7);
    r.FailAt(r.table().get(field), field,
             e.allowed().empty() ? "a value the scenario accepts for " + key
                                 : e.allowed() + " (the range of " + key + ")",
             "the scenario rejects " + key + " = " + TomlFloatText(value) + ": " + detail);
  }
}

GainSpec ReadGain(Reader& e, const toml::table& effective,
                  const std::vector<std::string>& controllers) {
  GainSpec g;
  g.key = e.RequiredString("key");
  const toml::node* key_node = e.table().get("key");
  if (!g.key.starts_with(kControllersPrefix))
    e.FailAt(key_node, "key", "a key path of a controller (\"controllers.<name>.<gain>\")");
  const std::string rest = g.key.substr(kControllersPrefix.size());
  g.controller = rest.substr(0, rest.find_first_of(".["));
  if (std::find(controllers.begin(), controllers.end(), g.controller) == controllers.end()) {
    const std::string near = scenario::NearestName(g.controller, controllers);
    e.FailAt(key_node, "key", "a key path of one of this scenario's controllers",
             "no controller is named \"" + g.controller + "\"" +
                 (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
  }
  const toml::node* target = sweep::FindScenarioKey(effective, g.key);
  if (target == nullptr)
    TryBound(effective, e, "key", g.key, 0.0);  // the scenario library names the unknown key
  if (target == nullptr || !target->is_floating_point())
    e.FailAt(key_node, "key", "a key path of a real-valued gain",
             target == nullptr ? "the effective scenario has no such key"
                               : "the scenario's value there is not a real number");
  g.start = target->as_floating_point()->get();
  g.scale = e.Enum("scale", GainScale::kLinear);
  g.min = e.RequiredNumber("min", "a finite number", "every gain needs its bounds");
  g.max = e.RequiredNumber("max", "a finite number greater than min", "every gain needs its bounds");
  if (!(g.max > g.min))
    e.Fail(e.table().get("max"), e.Key("max"), TomlFloatText(g.max),
           "greater than min (" + TomlFloatText(g.min) + ")", "the bounds are reversed or equal");
  if (g.scale == GainScale::kLog && !(g.min > 0.0))
    e.Fail(e.table().get("min"), e.Key("min"), TomlFloatText(g.min), "> 0",
           "a log-scale gain needs positive bounds");
  if (!(g.start >= g.min && g.start <= g.max))
    e.FailAt(key_node, "key", "a gain whose scenario value lies within [min, max]",
             "the scenario's value " + TomlFloatText(g.start) + " is the starting point and lies " +
                 "outside [" + TomlFloatText(g.min) + ", " + TomlFloatText(g.max) + "]");
  TryBound(effective, e, "min", g.key, g.min);
  TryBound(effective, e, "max", g.key, g.max);
  e.Finish();
  return g;
}

ObjectiveTerm ReadTerm(Reader& e, const std::vector<std::string>& metric_names) {
  ObjectiveTerm t;
  t.metric = e.RequiredString("metric");
  const auto it = std::find(metric_names.begin(), metric_names.end(), t.metric);
  if (it == metric_names.end()) {
    const std::string near = scenario::NearestName(t.metric, metric_names);
    e.FailAt(e.table().get("metric"), "metric",
             "a metric of this scenario's runs (docs/sweeps.md, e.g. \"whole.z.rmse\")",
             near.empty() ? "" : "did you mean \"" + near + "\"?");
  }
  t.column = static_cast<std::size_t>(it - metric_names.begin());
  t.weight = e.Number("weight", 1.0, {scenario::NumberDomain::kPositive});
  e.Finish();
  return t;
}

}  // namespace

std::vector<GainSpec> TuneSpec::GainsOf(std::string_view controller) const {
  std::vector<GainSpec> out;
  for (const GainSpec& g : gains)
    if (g.controller == controller) out.push_back(g);
  return out;
}

std::uint64_t PopulationOf(Algorithm algorithm, std::uint64_t population, std::size_t dimension) {
  switch (algorithm) {
    case Algorithm::kCmaes:
      if (population > 0) return population;
      return std::max<std::uint64_t>(
          5, 4 + static_cast<std::uint64_t>(std::floor(3.0 * std::log(static_cast<double>(dimension)))));
    case Algorithm::kPso: return population > 0 ? population : 20;
    default: return 1;
  }
}

std::string TuneSpec::ToToml() const {
  std::string s = "[tune]\nalgorithm = \"" + std::string(EnumName(algorithm)) +
                  "\"\nbudget = " + std::to_string(budget) + "\nseed = " + std::to_string(seed) +
                  "\npopulation = " + std::to_string(population) +
                  "\npenalty = " + TomlFloatText(penalty) + "\nstatistic = \"" +
                  std::string(EnumName(statistic)) + "\"\nlevel = " + TomlFloatText(level) +
                  "\nsamples = " + std::to_string(samples) + "\nmax_reaching_time = " +
                  TomlFloatText(max_reaching_time) + "\ncontrollers = [";
  for (std::size_t i = 0; i < controllers.size(); ++i)
    s += (i ? ", \"" : "\"") + controllers[i] + "\"";
  s += "]\nconstraints = [";
  for (std::size_t i = 0; i < constraints.size(); ++i)
    s += (i ? ", \"" : "\"") + std::string(EnumName(constraints[i])) + "\"";
  s += "]\nconstraint_axes = [";
  for (std::size_t i = 0; i < constraint_axes.size(); ++i)
    s += (i ? ", \"" : "\"") + std::string(EnumName(constraint_axes[i])) + "\"";
  s += "]\n";
  for (const GainSpec& g : gains)
    s += "[[tune.gain]]\nkey = \"" + g.key + "\"\nmin = " + TomlFloatText(g.min) +
         "\nmax = " + TomlFloatText(g.max) + "\nscale = \"" + std::string(EnumName(g.scale)) +
         "\"\n";
  for (const ObjectiveTerm& t : objective)
    s += "[[tune.objective]]\nmetric = \"" + t.metric + "\"\nweight = " + TomlFloatText(t.weight) +
         "\n";
  return s;
}

TuneSpec ParseTuneSpec(const toml::table& tune, const toml::table& effective,
                       std::string_view source, const std::vector<std::string>& metric_names,
                       const std::vector<std::string>& controllers, bool has_sweep) {
  TuneSpec spec;
  Reader r = TuneReader(tune, "tune", source);
  spec.algorithm = r.Enum("algorithm", Algorithm::kCmaes);
  spec.budget = static_cast<std::uint64_t>(r.Integer(
      "budget", 200, 1, static_cast<std::int64_t>(kMaxBudget), " evaluations per controller"));
  spec.seed = static_cast<std::uint64_t>(
      r.Integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  spec.population = static_cast<std::uint64_t>(
      r.Integer("population", 0, 0, 100000, " (0: the algorithm's default)"));
  spec.threads = static_cast<unsigned>(r.Integer("threads", 0, 0, 1024, " (0: every core)"));
  spec.penalty = r.Number("penalty", spec.penalty, {scenario::NumberDomain::kPositive});
  spec.statistic = r.Enum("statistic", Statistic::kMean);
  spec.level = r.Number("level", spec.level, {scenario::NumberDomain::kOpen, 0.0, 1.0});
  spec.samples = static_cast<std::uint64_t>(r.Integer(
      "samples", 0, 0, static_cast<std::int64_t>(sweep::kMaxSamples),
      " (0: the scenario itself; N: the first N samples of its [sweep] table)"));
  if (spec.samples > 0 && !has_sweep)
    r.Fail(tune.get("samples"), r.Key("samples"), std::to_string(spec.samples),
           "0 for this file", "robust tuning draws its samples from a [sweep] table, and this "
                              "file has none");
  if (spec.statistic != Statistic::kMean && spec.samples == 0)
    r.Fail(tune.get("statistic"), r.Key("statistic"), std::string(EnumName(spec.statistic)),
           "\"mean\" when tune.samples = 0", "a quantile or CVaR needs Monte Carlo samples");

  const toml::array* gains = r.TableArray("gain");
  if (gains == nullptr || gains->empty())
    r.FailAt(tune.get("gain"), "gain", "one or more [[tune.gain]] tables",
             "name the gains to tune: key, min, max (docs/tuning.md)");
  for (std::size_t i = 0; i < gains->size(); ++i) {
    Reader e = TuneReader(*gains->get(i)->as_table(), "tune.gain[" + std::to_string(i) + "]", source);
    GainSpec g = ReadGain(e, effective, controllers);
    for (const GainSpec& other : spec.gains)
      if (other.key == g.key)
        e.FailAt(e.table().get("key"), "key", "a key no other [[tune.gain]] names");
    spec.gains.push_back(std::move(g));
  }
  // The tuned controllers in the scenario's order; tune.controller picks one of them.
  for (const std::string& c : controllers)
    if (!spec.GainsOf(c).empty()) spec.controllers.push_back(c);
  if (const toml::node* n = r.Get("controller")) {
    if (!n->is_string()) r.FailAt(n, "controller", "the name of a controller with gains");
    const std::string pick = n->as_string()->get();
    if (std::find(spec.controllers.begin(), spec.controllers.end(), pick) == spec.controllers.end()) {
      std::string names;
      for (const std::string& c : spec.controllers) names += (names.empty() ? "\"" : ", \"") + c + "\"";
      r.FailAt(n, "controller", "one of the controllers that [[tune.gain]] names: " + names);
    }
    spec.controllers = {pick};
    std::erase_if(spec.gains, [&](const GainSpec& g) { return g.controller != pick; });
  }

  const toml::array* terms = r.TableArray("objective");
  if (terms == nullptr || terms->empty())
    r.FailAt(tune.get("objective"), "objective", "one or more [[tune.objective]] tables",
             "a weighted sum of metrics: metric, weight (docs/tuning.md)");
  for (std::size_t i = 0; i < terms->size(); ++i) {
    Reader e =
        TuneReader(*terms->get(i)->as_table(), "tune.objective[" + std::to_string(i) + "]", source);
    spec.objective.push_back(ReadTerm(e, metric_names));
  }

  if (const toml::node* n = r.Get("constraints")) {
    const toml::array* a = n->as_array();
    if (a == nullptr) r.FailAt(n, "constraints", "an array of " + EnumAllowed<Constraint>());
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node* c = a->get(i);
      const std::string k = "constraints[" + std::to_string(i) + "]";
      const auto v = c->is_string() ? EnumFromName<Constraint>(c->as_string()->get()) : std::nullopt;
      if (!v) r.FailAt(c, k, EnumAllowed<Constraint>());
      if (std::find(spec.constraints.begin(), spec.constraints.end(), *v) == spec.constraints.end())
        spec.constraints.push_back(*v);
    }
  }
  if (const toml::node* n = r.Get("constraint_axes")) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty())
      r.FailAt(n, "constraint_axes", "a non-empty array of axis names (\"x\" .. \"yaw\")");
    spec.constraint_axes.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node* e = a->get(i);
      const auto v = e->is_string() ? EnumFromName<Axis>(e->as_string()->get()) : std::nullopt;
      if (!v) r.FailAt(e, "constraint_axes[" + std::to_string(i) + "]", EnumAllowed<Axis>());
      spec.constraint_axes.push_back(*v);
    }
    if (spec.constraints.empty())
      r.FailAt(n, "constraint_axes", "absent unless tune.constraints names a constraint");
  }
  const bool bound = std::find(spec.constraints.begin(), spec.constraints.end(),
                               Constraint::kFiniteTimeBound) != spec.constraints.end();
  if (bound)
    spec.max_reaching_time = r.RequiredNumber("max_reaching_time", "a number > 0 [s]",
                                              "the finite_time_bound constraint needs its limit");
  else if (tune.contains("max_reaching_time"))
    r.FailAt(tune.get("max_reaching_time"), "max_reaching_time",
             "absent unless tune.constraints has \"finite_time_bound\"");
  if (bound && !(spec.max_reaching_time > 0.0))
    r.Fail(tune.get("max_reaching_time"), r.Key("max_reaching_time"),
           TomlFloatText(spec.max_reaching_time), "> 0 [s]");

  for (const std::string& c : spec.controllers) {
    const std::size_t n = spec.GainsOf(c).size();
    if (spec.algorithm == Algorithm::kBobyqa && n < 2)
      r.Fail(tune.get("algorithm"), r.Key("algorithm"), "\"bobyqa\"",
             "an algorithm for one gain (cmaes, pso, cobyla, neldermead)",
             "BOBYQA needs two gains or more; controller " + c + " has one");
    // pagmo's CMA-ES refuses fewer than 5 individuals at run time, after the folder is made,
    // and its PSO crashes with one particle: refused here instead, naming the key.
    const std::uint64_t fewest = spec.algorithm == Algorithm::kCmaes ? 5
                                 : spec.algorithm == Algorithm::kPso  ? 2
                                                                      : 0;
    if (spec.population > 0 && spec.population < fewest)
      r.Fail(tune.get("population"), r.Key("population"), std::to_string(spec.population),
             "0 (the algorithm's default) or at least " + std::to_string(fewest),
             std::string(EnumName(spec.algorithm)) + " needs " + std::to_string(fewest) +
                 " individuals or more");
    const std::uint64_t pop = PopulationOf(spec.algorithm, spec.population, n);
    const std::uint64_t least = MinimumBudget(spec.algorithm, pop);
    if (spec.budget < least)
      r.Fail(tune.get("budget"), r.Key("budget"), std::to_string(spec.budget),
             "at least " + std::to_string(least),
             std::string(EnumName(spec.algorithm)) + " flies " + std::to_string(pop) +
                 " candidates per generation and needs two generations (controller " + c + ")");
  }
  r.Finish();
  return spec;
}

}  // namespace quadsmc::tune
