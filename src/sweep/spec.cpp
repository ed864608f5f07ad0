// The [sweep] table: schema, validation and the per-sample draws (docs/sweeps.md).
#include "quadsmc/sweep/spec.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "quadsmc/common/types.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/metrics/metric_names.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/sweep/random.hpp"
#include "quadsmc/sweep/results.hpp"
#include "quadsmc/math/scalar.hpp"
#include "scenario/strict_reader.hpp"

namespace quadsmc::sweep {
namespace {

using scenario::ScenarioError;

/// A truncated normal must keep at least this much probability inside [min, max]: below it the
/// inverse-CDF draw loses its precision (the bounds sit about 7 standard deviations out).
constexpr double kMinTruncatedMass = 1e-12;

/// The scenario-file spelling of each DistributionKind, in the order of its values.
constexpr std::array<std::string_view, 7> kDistributionNames = {
    "uniform", "normal", "truncated_normal", "log_uniform", "choice", "relative", "seed"};
static_assert(kDistributionNames.size() ==
              static_cast<std::size_t>(DistributionKind::kSeed) + 1);

/// The detail of a message about a missing bound or parameter of a distribution.
constexpr std::string_view kRequired = "required for this distribution";

std::string Quote(std::string_view s) { return "\"" + std::string(s) + "\""; }

using Reader = scenario::detail::StrictReader;

/// A reader of a table of the [sweep] schema (messages in the sweep's form).
Reader SweepReader(const toml::table& t, std::string path, std::string_view source) {
  return Reader(t, std::move(path), source, scenario::detail::MessageForm::kSweep);
}

/// Tries `key = toml_text` on a copy of the effective scenario; rethrows the scenario library's
/// complaint as an error at the `key` of the entry `r` reads.
void TryValue(const toml::table& effective, const Reader& r, const std::string& key,
              const std::string& toml_text) {
  try {
    toml::table t = effective;
    scenario::ApplyOverride(t, key, toml_text);
    (void)scenario::ScenarioFromTable(t, r.source());
  } catch (const ScenarioError& e) {
    // The scenario library's message without its location (that of a trial value, not the
    // user's): "plant.mas: unknown key (did you mean 'plant.mass'?); allowed here: ...".
    std::string detail = e.what();
    const std::size_t at = detail.find("error: ");
    if (at != std::string::npos) detail = detail.substr(at + 7);
    r.FailAt(r.table().get("key"), "key", "",
             "the scenario rejects " + key + " = " + toml_text + ": " + detail);
  }
}

/// A TOML value node as override text and as CSV cell text.
void ValueTexts(const toml::node& n, const Reader& r, std::string_view k, std::string* text,
                std::string* cell) {
  if (const auto* s = n.as_string()) {
    const std::string& v = s->get();
    for (const char c : v)
      if (static_cast<unsigned char>(c) < 0x20 || c == '"' || c == '\\')
        r.FailAt(&n, k, "strings without control characters, quotes or backslashes");
    *text = Quote(v);
    *cell = v;
  } else if (const auto* f = n.as_floating_point()) {
    if (!std::isfinite(f->get())) r.FailAt(&n, k, "finite numbers");
    *text = TomlFloatText(f->get());
    *cell = NumberText(f->get());
  } else if (const auto* i = n.as_integer()) {
    *text = *cell = std::to_string(i->get());
  } else if (const auto* b = n.as_boolean()) {
    *text = *cell = b->get() ? "true" : "false";
  } else {
    r.FailAt(&n, k, "numbers, strings or booleans");
  }
}

/// The entry's `values`: a non-empty array, each value as override text and as CSV cell text
/// (a choice distribution and a grid axis read it alike).
void ReadValueList(Reader& r, std::vector<std::string>& texts, std::vector<std::string>& cells) {
  const toml::node* n = r.Get("values");
  const toml::array* a = n != nullptr ? n->as_array() : nullptr;
  if (a == nullptr || a->empty()) r.FailAt(n, "values", "a non-empty array of values");
  for (std::size_t i = 0; i < a->size(); ++i) {
    std::string text, cell;
    ValueTexts(*a->get(i), r, "values[" + std::to_string(i) + "]", &text, &cell);
    texts.push_back(text);
    cells.push_back(cell);
  }
}

DistributionKind ReadKind(Reader& r) {
  const toml::node* n = r.Get("distribution");
  const std::vector<std::string> names(kDistributionNames.begin(), kDistributionNames.end());
  std::string allowed;
  for (std::size_t i = 0; i < names.size(); ++i)
    allowed += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + Quote(names[i]);
  if (n == nullptr || !n->is_string()) r.FailAt(n, "distribution", allowed);
  const std::string v = n->as_string()->get();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (v == names[i]) return static_cast<DistributionKind>(i);
  const std::string near = scenario::NearestName(v, names);
  r.FailAt(n, "distribution", allowed, near.empty() ? "" : "did you mean \"" + near + "\"?");
}

ParameterSpec ReadParameter(Reader& r, const toml::table& effective) {
  ParameterSpec p;
  p.key = r.RequiredString("key");
  const toml::node* key_node = r.table().get("key");
  p.kind = ReadKind(r);
  const toml::node* target = FindScenarioKey(effective, p.key);
  const bool numeric_kind = p.kind != DistributionKind::kChoice && p.kind != DistributionKind::kSeed;
  if (p.kind == DistributionKind::kSeed && (target == nullptr || !target->is_integer())) {
    if (target == nullptr) TryValue(effective, r, p.key, "0");
    r.FailAt(key_node, "key", "a key whose value is an integer (distribution = \"seed\")",
             target == nullptr ? "" : p.key + " holds " + r.Text(*target));
  }
  if (numeric_kind) {
    if (target == nullptr) {
      // Not in the effective scenario: let the scenario library say why (unknown key, with
      // its "did you mean"), else it is a key we cannot perturb numerically.
      TryValue(effective, r, p.key, "0.0");
      r.FailAt(key_node, "key", "a numeric scenario key (see `quadsmc check FILE` for every key)");
    }
    if (target->is_integer() || !target->is_floating_point())
      r.FailAt(key_node, "key", "a key whose value is a float",
               p.key + " holds " + r.Text(*target) + "; use distribution = \"choice\" or a grid");
  }
  std::vector<double> tries;
  switch (p.kind) {
    case DistributionKind::kUniform:
    case DistributionKind::kLogUniform: {
      p.min = r.RequiredNumber("min", "a finite number", kRequired);
      p.max = r.RequiredNumber("max", "a finite number > min", kRequired);
      if (!(p.max > p.min))
        r.FailAt(r.table().get("max"), "max", "> min (" + FormatDouble(p.min) + ")",
                 "the range is empty");
      if (p.kind == DistributionKind::kLogUniform && !(p.min > 0.0))
        r.FailAt(r.table().get("min"), "min", "finite and > 0 (log_uniform)");
      tries = {p.min, p.max};
      break;
    }
    case DistributionKind::kNormal:
    case DistributionKind::kTruncatedNormal: {
      p.mean = r.RequiredNumber("mean", "a finite number", kRequired);
      p.std_dev = r.RequiredNumber("std_dev", "finite and > 0", kRequired);
      if (!(p.std_dev > 0.0)) r.FailAt(r.table().get("std_dev"), "std_dev", "finite and > 0");
      tries = {p.mean};
      if (p.kind == DistributionKind::kTruncatedNormal) {
        p.min = r.RequiredNumber("min", "a finite number", kRequired);
        p.max = r.RequiredNumber("max", "a finite number > min", kRequired);
        if (!(p.max > p.min))
          r.FailAt(r.table().get("max"), "max", "> min (" + FormatDouble(p.min) + ")",
                   "the range is empty");
        const double a = (p.min - p.mean) / p.std_dev, b = (p.max - p.mean) / p.std_dev;
        const double mass =
            a > 0.0 ? NormalUpperTail(a) - NormalUpperTail(b) : NormalCdf(b) - NormalCdf(a);
        if (!(mass >= kMinTruncatedMass))
          r.FailAt(r.table().get("max"), "max",
                   "within about 7 std_dev of the mean together with min",
                   "[min, max] holds a probability of " + FormatDouble(mass) +
                       " under the normal(mean, std_dev)");
        tries = {p.min, p.max};
      }
      break;
    }
    case DistributionKind::kRelative: {
      p.percent = r.RequiredNumber("percent", "in the open interval (0, 100)", kRequired);
      if (!(p.percent > 0.0 && p.percent < 100.0))
        r.FailAt(r.table().get("percent"), "percent", "in the open interval (0, 100)");
      p.nominal = target->as_floating_point()->get();
      if (p.nominal == 0.0)
        r.FailAt(key_node, "key", "a key whose nominal value is not 0",
                 "a relative perturbation of 0 is 0; use uniform or normal");
      const double f = p.percent / 100.0;
      tries = {p.nominal * (1.0 - f), p.nominal * (1.0 + f)};
      break;
    }
    case DistributionKind::kChoice: {
      ReadValueList(r, p.values, p.cells);
      for (const std::string& v : p.values) TryValue(effective, r, p.key, v);
      break;
    }
    case DistributionKind::kSeed:
      TryValue(effective, r, p.key, "0");
      break;
  }
  for (const double v : tries) TryValue(effective, r, p.key, TomlFloatText(v));
  r.Finish();
  return p;
}

GridAxis ReadGridAxis(Reader& r, const toml::table& effective) {
  GridAxis g;
  g.key = r.RequiredString("key");
  ReadValueList(r, g.values, g.cells);
  for (const std::string& v : g.values) TryValue(effective, r, g.key, v);
  r.Finish();
  return g;
}

double DrawValue(const ParameterSpec& p, double u_closed, double u_open) {
  switch (p.kind) {
    case DistributionKind::kUniform:
      return std::min(p.max, p.min + u_closed * (p.max - p.min));
    case DistributionKind::kNormal:
      return p.mean + p.std_dev * NormalQuantile(u_open);
    case DistributionKind::kTruncatedNormal: {
      const double a = (p.min - p.mean) / p.std_dev, b = (p.max - p.mean) / p.std_dev;
      double z = 0.0;
      if (a > 0.0) {  // both bounds in the upper tail: work with Q = 1 - Phi (no cancellation)
        const double qa = NormalUpperTail(a), qb = NormalUpperTail(b);
        z = NormalUpperQuantile(qa - u_open * (qa - qb));
      } else {
        const double pa = NormalCdf(a), pb = NormalCdf(b);
        z = NormalQuantile(pa + u_open * (pb - pa));
      }
      return std::clamp(p.mean + p.std_dev * z, p.min, p.max);
    }
    case DistributionKind::kLogUniform: {
      const double la = math::Log(p.min), lb = math::Log(p.max);
      return std::clamp(math::Exp(la + u_closed * (lb - la)), p.min, p.max);
    }
    case DistributionKind::kRelative:
      return p.nominal * (1.0 + p.percent / 100.0 * (2.0 * u_closed - 1.0));
    case DistributionKind::kChoice:
    case DistributionKind::kSeed:
      break;
  }
  return 0.0;
}

}  // namespace

/// The node a scenario key path names in a fully explicit (effective) table, or nullptr.
/// Same syntax as scenario::ApplyOverride: keys, [i] indices, array-of-table elements by name,
/// axis names into six-element arrays.
const toml::node* FindScenarioKey(const toml::table& root, std::string_view path) {
  const toml::node* cur = &root;
  std::size_t i = 0;
  while (i < path.size() && cur != nullptr) {
    std::size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
    const std::string key(path.substr(i, end - i));
    if (key.empty()) return nullptr;
    if (const toml::table* t = cur->as_table()) {
      cur = t->get(key);
    } else if (const toml::array* a = cur->as_array()) {
      const toml::node* next = nullptr;
      for (const toml::node& e : *a) {
        const toml::table* et = e.as_table();
        if (et == nullptr) continue;
        const toml::node* n = et->get("name");
        if (n == nullptr) n = et->get("preset");
        if (n != nullptr && n->is_string() && n->as_string()->get() == key) next = &e;
      }
      if (next == nullptr && a->size() == static_cast<std::size_t>(kNumAxes)) {
        for (int ax = 0; ax < kNumAxes; ++ax)
          if (key == kAxisNames[static_cast<std::size_t>(ax)])
            next = a->get(static_cast<std::size_t>(ax));
      }
      cur = next;
    } else {
      return nullptr;
    }
    i = end;
    while (cur != nullptr && i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) return nullptr;
      std::size_t index = 0;
      for (std::size_t k = i + 1; k < close; ++k) {
        if (path[k] < '0' || path[k] > '9') return nullptr;
        index = index * 10 + static_cast<std::size_t>(path[k] - '0');
      }
      const toml::array* a = cur->as_array();
      cur = a != nullptr ? a->get(index) : nullptr;
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') return nullptr;
      ++i;
    }
  }
  return cur;
}

std::string_view DistributionName(DistributionKind kind) {
  return kDistributionNames[static_cast<std::size_t>(kind)];
}

std::uint64_t SweepSpec::GridPoints() const {
  std::uint64_t g = 1;
  for (const GridAxis& a : grid) g *= a.values.size();
  return g;
}

std::vector<std::string> SweepSpec::DrawnColumns() const {
  std::vector<std::string> c;
  for (const ParameterSpec& p : parameters) c.push_back(p.key);
  for (const GridAxis& g : grid) c.push_back(g.key);
  return c;
}

std::string SweepSpec::ToToml() const {
  std::ostringstream os;
  auto list = [](const std::vector<std::string>& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
    return out + "]";
  };
  os << "[sweep]\nsamples = " << samples << "\nseed = " << seed << "\nbootstrap = " << bootstrap
     << "\n";
  std::vector<std::string> quoted;
  for (const std::string& c : compare) quoted.push_back(Quote(c));
  os << "compare = " << list(quoted) << "\n";
  for (const ParameterSpec& p : parameters) {
    os << "\n[[sweep.vary]]\nkey = " << Quote(p.key)
       << "\ndistribution = " << Quote(DistributionName(p.kind)) << "\n";
    switch (p.kind) {
      case DistributionKind::kUniform:
      case DistributionKind::kLogUniform:
        os << "min = " << TomlFloatText(p.min) << "\nmax = " << TomlFloatText(p.max) << "\n";
        break;
      case DistributionKind::kTruncatedNormal:
        os << "min = " << TomlFloatText(p.min) << "\nmax = " << TomlFloatText(p.max) << "\n";
        [[fallthrough]];
      case DistributionKind::kNormal:
        os << "mean = " << TomlFloatText(p.mean) << "\nstd_dev = " << TomlFloatText(p.std_dev)
           << "\n";
        break;
      case DistributionKind::kRelative:
        os << "percent = " << TomlFloatText(p.percent)
           << "\n# nominal = " << TomlFloatText(p.nominal) << "\n";
        break;
      case DistributionKind::kChoice:
        os << "values = " << list(p.values) << "\n";
        break;
      case DistributionKind::kSeed:
        break;
    }
  }
  for (const GridAxis& g : grid)
    os << "\n[[sweep.grid]]\nkey = " << Quote(g.key) << "\nvalues = " << list(g.values) << "\n";
  return os.str();
}

std::vector<Assignment> DrawSample(const SweepSpec& spec, std::uint64_t index) {
  std::vector<Assignment> out;
  out.reserve(spec.parameters.size() + spec.grid.size());
  const std::uint64_t seed = SampleSeed(spec.seed, index);
  for (const ParameterSpec& p : spec.parameters) {
    // One 64-bit draw per parameter and sample, from the stream of its key path.
    const std::uint64_t bits = CounterBits(seed, StreamOfName(p.key), 0);
    if (p.kind == DistributionKind::kChoice) {
      const std::size_t n = p.values.size();
      const std::size_t i =
          std::min(n - 1, static_cast<std::size_t>(UnitFromBits(bits) * static_cast<double>(n)));
      out.push_back({p.key, p.values[i], p.cells[i]});
      continue;
    }
    if (p.kind == DistributionKind::kSeed) {  // 63 bits: every value a TOML integer holds
      const std::string v = std::to_string(bits >> 1);
      out.push_back({p.key, v, v});
      continue;
    }
    const double v = DrawValue(p, UnitFromBits(bits), OpenUnitFromBits(bits));
    out.push_back({p.key, TomlFloatText(v), NumberText(v)});
  }
  // Grid point index % G, the last axis varying fastest.
  std::uint64_t point = index % spec.GridPoints();
  std::vector<std::size_t> coords(spec.grid.size());
  for (std::size_t a = spec.grid.size(); a-- > 0;) {
    coords[a] = static_cast<std::size_t>(point % spec.grid[a].values.size());
    point /= spec.grid[a].values.size();
  }
  for (std::size_t a = 0; a < spec.grid.size(); ++a)
    out.push_back(
        {spec.grid[a].key, spec.grid[a].values[coords[a]], spec.grid[a].cells[coords[a]]});
  return out;
}

SweepSpec ParseSweepSpec(const toml::table& sweep, const toml::table& effective,
                         std::string_view source, const std::vector<std::string>& metric_names) {
  SweepSpec spec;
  Reader r = SweepReader(sweep, "sweep", source);

  std::vector<std::string> keys;
  auto unique_key = [&](const std::string& key, const Reader& entry) {
    if (std::find(keys.begin(), keys.end(), key) != keys.end())
      entry.FailAt(entry.table().get("key"), "key", "a key no other sweep entry draws",
                   "each scenario key may be varied by one [[sweep.vary]] or [[sweep.grid]] entry");
    keys.push_back(key);
  };
  if (const toml::array* a = r.TableArray("vary")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      Reader e = SweepReader(*a->get(i)->as_table(), r.Key("vary") + "[" + std::to_string(i) + "]",
                             source);
      spec.parameters.push_back(ReadParameter(e, effective));
      unique_key(spec.parameters.back().key, e);
    }
  }
  if (const toml::array* a = r.TableArray("grid")) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      Reader e = SweepReader(*a->get(i)->as_table(), r.Key("grid") + "[" + std::to_string(i) + "]",
                             source);
      spec.grid.push_back(ReadGridAxis(e, effective));
      unique_key(spec.grid.back().key, e);
    }
  }
  // The grid size, checked before it can overflow.
  std::uint64_t points = 1;
  for (std::size_t a = 0; a < spec.grid.size(); ++a) {
    points *= spec.grid[a].values.size();
    if (points > kMaxSamples)
      r.Fail(sweep.get("grid"), r.Key("grid"), "(" + std::to_string(points) + "+ points)",
             "at most " + std::to_string(kMaxSamples) + " grid points (the sample limit)");
  }
  const std::int64_t max = static_cast<std::int64_t>(kMaxSamples);
  const toml::node* samples_node = sweep.get("samples");
  if (samples_node == nullptr && spec.grid.empty())
    r.FailAt(samples_node, "samples", "an integer in [1, " + std::to_string(kMaxSamples) + "]",
             "a sweep without a grid needs its number of samples");
  spec.samples = static_cast<std::uint64_t>(
      r.Integer("samples", static_cast<std::int64_t>(points), 1, max,
                " (at most " + std::to_string(kMaxSamples) + " samples per sweep)"));
  if (spec.samples % points != 0)
    r.Fail(samples_node, r.Key("samples"), std::to_string(spec.samples),
           "a multiple of the grid size (" + std::to_string(points) + " points)",
           "every grid point gets samples / points replicates");
  spec.seed =
      static_cast<std::uint64_t>(r.Integer("seed", 0, 0, std::numeric_limits<std::int64_t>::max()));
  spec.bootstrap = static_cast<std::uint64_t>(r.Integer("bootstrap", 1000, 0,
                                                        static_cast<std::int64_t>(kMaxBootstrap),
                                                        " (0: no confidence intervals)"));
  if (const toml::node* n = r.Get("compare")) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->empty()) r.FailAt(n, "compare", "a non-empty array of metric names");
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node* e = a->get(i);
      const std::string k = "compare[" + std::to_string(i) + "]";
      if (!e->is_string()) r.FailAt(e, k, "a metric name (a string)");
      const std::string m = e->as_string()->get();
      if (std::find(metric_names.begin(), metric_names.end(), m) == metric_names.end()) {
        const std::string near = scenario::NearestName(m, metric_names);
        r.FailAt(e, k, "a metric of this scenario (docs/sweeps.md, e.g. \"whole.z.rmse\")",
                 near.empty() ? "" : "did you mean \"" + near + "\"?");
      }
      spec.compare.push_back(m);
    }
  } else if (!metric_names.empty()) {
    const std::string window = metric_names.front().substr(0, metric_names.front().find('.'));
    static_assert(kAxisMetricNames[0].member == &AxisMetrics::rmse);
    const std::string rmse(kAxisMetricNames[0].name);
    for (const char* axis : kAxisNames) spec.compare.push_back(window + "." + axis + "." + rmse);
  }
  r.Finish();
  return spec;
}

}  // namespace quadsmc::sweep
