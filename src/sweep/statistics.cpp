// Completion rates, quantiles with bootstrap intervals, paired win rates (docs/sweeps.md).
#include "quadsmc/sweep/statistics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <tuple>

#include "quadsmc/scenario/names.hpp"
#include "quadsmc/sweep/random.hpp"

namespace quadsmc::sweep {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kZ95 = 1.959963984540054;                    // Phi^-1(0.975)
constexpr std::array<double, 3> kLevels = {0.05, 0.5, 0.95};  // p5, median, p95

/// Wilson score interval for k successes in n trials (n > 0).
std::pair<double, double> WilsonInterval(std::uint64_t k, std::uint64_t n) {
  if (n == 0) return {kNan, kNan};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double z2 = kZ95 * kZ95, denom = 1.0 + z2 / nn;
  const double center = (p + z2 / (2.0 * nn)) / denom;
  const double half = kZ95 * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

/// The three type-7 quantiles (kLevels) of the multiset that gives value values[order[t]]
/// counts[order[t]] copies, `order` ascending by value. One pass over `order`.
std::array<double, 3> WeightedQuantiles(const std::vector<double>& values,
                                        const std::vector<std::uint32_t>& order,
                                        const std::vector<std::uint32_t>& counts) {
  std::uint64_t n = 0;
  for (const std::uint32_t j : order) n += counts[j];
  std::array<double, 3> out = {kNan, kNan, kNan};
  if (n == 0) return out;
  // Ranks needed: floor(h) and floor(h) + 1 per level. They are not ascending when two levels
  // share floor(h) (n <= 3: for n = 2 every level needs ranks 0 and 1), so the pass visits them
  // in rank order (`by_rank`).
  std::array<std::uint64_t, 6> ranks{};
  std::array<double, 3> frac{};
  for (std::size_t l = 0; l < kLevels.size(); ++l) {
    const double h = static_cast<double>(n - 1) * kLevels[l];
    const double lo = std::floor(h);
    frac[l] = h - lo;
    ranks[2 * l] = static_cast<std::uint64_t>(lo);
    ranks[2 * l + 1] = std::min(n - 1, ranks[2 * l] + 1);
  }
  std::array<std::size_t, 6> by_rank{};
  std::iota(by_rank.begin(), by_rank.end(), std::size_t{0});
  std::stable_sort(by_rank.begin(), by_rank.end(),
                   [&ranks](std::size_t x, std::size_t y) { return ranks[x] < ranks[y]; });
  std::array<double, 6> at{};
  std::size_t next = 0;
  std::uint64_t cumulative = 0;
  for (std::size_t t = 0; t < order.size() && next < ranks.size(); ++t) {
    cumulative += counts[order[t]];
    while (next < ranks.size() && ranks[by_rank[next]] < cumulative)
      at[by_rank[next++]] = values[order[t]];
  }
  for (std::size_t l = 0; l < kLevels.size(); ++l)
    out[l] = at[2 * l] + frac[l] * (at[2 * l + 1] - at[2 * l]);
  return out;
}

/// Paired ranking key of one run on one metric: diverged < nan < number (lower number better).
int Category(const RunOutcome& run, double v) {
  if (!run.completed()) return 2;
  return std::isnan(v) ? 1 : 0;
}

// --- JSON text (written by hand: fixed key order, shortest round-trip numbers) --------------

std::string JsonNumber(double v) { return std::isfinite(v) ? NumberText(v) : "null"; }

std::string JsonInterval(double lo, double hi) {
  return "[" + JsonNumber(lo) + ", " + JsonNumber(hi) + "]";
}

std::string Fixed(double v, const char* format) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string Pad(std::string s, std::size_t width, bool right = false) {
  if (s.size() >= width) return s;
  const std::string fill(width - s.size(), ' ');
  return right ? fill + s : s + fill;
}

std::string EstimateText(const Estimate& e) {
  std::string s = Fixed(e.value, "%.4g");
  if (!std::isnan(e.ci_low))
    s += " [" + Fixed(e.ci_low, "%.4g") + ", " + Fixed(e.ci_high, "%.4g") + "]";
  return s;
}

}  // namespace

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNan;
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const double lo = std::floor(h);
  const std::size_t i = static_cast<std::size_t>(lo);
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - lo) * (sorted[i + 1] - sorted[i]);
}

SweepSummary Summarize(const TableLayout& layout, const SweepSpec& spec,
                       const std::vector<SampleResult>& results, const std::string& scenario_name,
                       const std::string& sweep_hash) {
  SweepSummary s;
  s.scenario = scenario_name;
  s.sweep_hash = sweep_hash;
  s.samples = results.size();
  const std::size_t n_metrics = layout.metrics.names.size();

  for (std::size_t c = 0; c < layout.controllers.size(); ++c) {
    ControllerSummary cs;
    cs.name = layout.controllers[c];
    cs.samples = results.size();
    std::array<std::uint64_t, 3> by_reason{};
    std::vector<std::uint32_t> completed;  // positions in `results`
    for (std::size_t i = 0; i < results.size(); ++i) {
      const RunOutcome& run = results[i].runs[c];
      if (run.completed()) {
        completed.push_back(static_cast<std::uint32_t>(i));
      } else {
        switch (run.reason) {
          case DivergenceReason::kNonFiniteState:
            ++by_reason[0];
            break;
          case DivergenceReason::kAttitudeLimit:
            ++by_reason[1];
            break;
          default:
            ++by_reason[2];
            break;
        }
      }
    }
    cs.completed = completed.size();
    cs.completion_rate =
        cs.samples > 0 ? static_cast<double>(cs.completed) / static_cast<double>(cs.samples) : kNan;
    std::tie(cs.rate_ci_low, cs.rate_ci_high) = WilsonInterval(cs.completed, cs.samples);
    cs.divergences = {
        {std::string(scenario::EnumName(DivergenceReason::kNonFiniteState)), by_reason[0]},
        {std::string(scenario::EnumName(DivergenceReason::kAttitudeLimit)), by_reason[1]},
        {std::string(scenario::EnumName(DivergenceReason::kPositionLimit)), by_reason[2]}};

    // Per metric: the completed samples' values (index j into `completed`) and their order.
    const std::size_t m_count = completed.size();
    std::vector<std::vector<double>> values(n_metrics, std::vector<double>(m_count));
    std::vector<std::vector<std::uint32_t>> orders(n_metrics);
    std::vector<std::uint32_t> ones(m_count, 1);
    for (std::size_t m = 0; m < n_metrics; ++m) {
      MetricSummary ms;
      ms.name = layout.metrics.names[m];
      for (std::size_t j = 0; j < m_count; ++j) {
        values[m][j] = results[completed[j]].runs[c].metrics[m];
        if (std::isnan(values[m][j]))
          ++ms.missing;
        else
          orders[m].push_back(static_cast<std::uint32_t>(j));
      }
      std::stable_sort(orders[m].begin(), orders[m].end(), [&](std::uint32_t x, std::uint32_t y) {
        return values[m][x] < values[m][y];
      });
      ms.n = orders[m].size();
      const auto q = WeightedQuantiles(values[m], orders[m], ones);
      ms.p5.value = q[0];
      ms.median.value = q[1];
      ms.p95.value = q[2];
      ms.p5.ci_low = ms.p5.ci_high = ms.median.ci_low = ms.median.ci_high = ms.p95.ci_low =
          ms.p95.ci_high = kNan;
      cs.metrics.push_back(ms);
    }

    // Bootstrap: resample b draws m_count completed samples with replacement (one multiset for
    // every metric of this controller), from its own stream: a pure function of (seed, c, b).
    if (spec.bootstrap > 0 && m_count > 0) {
      std::vector<std::vector<std::array<double, 3>>> est(
          n_metrics, std::vector<std::array<double, 3>>(spec.bootstrap));
      std::vector<std::uint32_t> counts(m_count);
      for (std::uint64_t b = 0; b < spec.bootstrap; ++b) {
        std::fill(counts.begin(), counts.end(), 0u);
        SplitMix64 rng(CounterBits(spec.seed, kBootstrapStream + c, b));
        for (std::size_t k = 0; k < m_count; ++k)
          ++counts[std::min(m_count - 1, rng.NextIndex(m_count))];
        for (std::size_t m = 0; m < n_metrics; ++m)
          est[m][b] = WeightedQuantiles(values[m], orders[m], counts);
      }
      for (std::size_t m = 0; m < n_metrics; ++m) {
        Estimate* targets[3] = {&cs.metrics[m].p5, &cs.metrics[m].median, &cs.metrics[m].p95};
        for (std::size_t l = 0; l < 3; ++l) {
          std::vector<double> e;
          e.reserve(spec.bootstrap);
          for (const auto& x : est[m])
            if (!std::isnan(x[l])) e.push_back(x[l]);
          std::sort(e.begin(), e.end());
          targets[l]->ci_low = Quantile(e, 0.025);
          targets[l]->ci_high = Quantile(e, 0.975);
        }
      }
    }
    s.controllers.push_back(std::move(cs));
  }

  for (std::size_t a = 0; a < layout.controllers.size(); ++a) {
    for (std::size_t b = a + 1; b < layout.controllers.size(); ++b) {
      for (const std::string& metric : spec.compare) {
        const auto it = std::find(layout.metrics.names.begin(), layout.metrics.names.end(), metric);
        if (it == layout.metrics.names.end()) continue;
        const std::size_t m = static_cast<std::size_t>(it - layout.metrics.names.begin());
        PairedComparison p;
        p.a = layout.controllers[a];
        p.b = layout.controllers[b];
        p.metric = metric;
        for (const SampleResult& r : results) {
          const double va = r.runs[a].metrics[m], vb = r.runs[b].metrics[m];
          const int ca = Category(r.runs[a], va), cb = Category(r.runs[b], vb);
          if (ca < cb || (ca == 0 && cb == 0 && va < vb))
            ++p.a_wins;
          else if (cb < ca || (ca == 0 && cb == 0 && vb < va))
            ++p.b_wins;
          else
            ++p.ties;
        }
        const double n = static_cast<double>(results.size());
        p.a_win_rate = n > 0 ? static_cast<double>(p.a_wins) / n : kNan;
        p.b_win_rate = n > 0 ? static_cast<double>(p.b_wins) / n : kNan;
        s.paired.push_back(p);
      }
    }
  }
  return s;
}

std::string SummaryJson(const SweepSummary& s, const SweepSpec& spec) {
  std::string o = "{\n";
  o += "  \"format\": \"quadsmc-sweep-summary-1\",\n";
  o += "  \"scenario\": " + JsonString(s.scenario) + ",\n";
  o += "  \"sweep_hash\": " + JsonString(s.sweep_hash) + ",\n";
  o += "  \"samples\": " + std::to_string(s.samples) + ",\n";
  o += "  \"seed\": " + std::to_string(spec.seed) + ",\n";
  o += "  \"bootstrap\": {\"resamples\": " + std::to_string(spec.bootstrap) +
       ", \"confidence\": 0.95, \"method\": \"percentile\"},\n";
  o += "  \"quantiles\": \"type 7 (linear interpolation between order statistics)\",\n";
  o += "  \"parameters\": [";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const ParameterSpec& p = spec.parameters[i];
    o += std::string(i ? "," : "") + "\n    {\"key\": " + JsonString(p.key) +
         ", \"distribution\": " + JsonString(DistributionName(p.kind));
    switch (p.kind) {
      case DistributionKind::kUniform:
      case DistributionKind::kLogUniform:
        o += ", \"min\": " + JsonNumber(p.min) + ", \"max\": " + JsonNumber(p.max);
        break;
      case DistributionKind::kNormal:
        o += ", \"mean\": " + JsonNumber(p.mean) + ", \"std_dev\": " + JsonNumber(p.std_dev);
        break;
      case DistributionKind::kTruncatedNormal:
        o += ", \"mean\": " + JsonNumber(p.mean) + ", \"std_dev\": " + JsonNumber(p.std_dev) +
             ", \"min\": " + JsonNumber(p.min) + ", \"max\": " + JsonNumber(p.max);
        break;
      case DistributionKind::kRelative:
        o += ", \"percent\": " + JsonNumber(p.percent) + ", \"nominal\": " + JsonNumber(p.nominal);
        break;
      case DistributionKind::kSeed:
        break;
      case DistributionKind::kChoice: {
        o += ", \"values\": [";
        for (std::size_t k = 0; k < p.values.size(); ++k) o += (k ? ", " : "") + p.values[k];
        o += "]";
        break;
      }
    }
    o += "}";
  }
  o += spec.parameters.empty() ? "],\n" : "\n  ],\n";
  o += "  \"grid\": [";
  for (std::size_t i = 0; i < spec.grid.size(); ++i) {
    o += std::string(i ? "," : "") + "\n    {\"key\": " + JsonString(spec.grid[i].key) +
         ", \"values\": [";
    for (std::size_t k = 0; k < spec.grid[i].values.size(); ++k)
      o += (k ? ", " : "") + spec.grid[i].values[k];
    o += "]}";
  }
  o += spec.grid.empty() ? "],\n" : "\n  ],\n";
  o += "  \"compare\": [";
  for (std::size_t i = 0; i < spec.compare.size(); ++i)
    o += (i ? ", " : "") + JsonString(spec.compare[i]);
  o += "],\n  \"controllers\": [";
  for (std::size_t c = 0; c < s.controllers.size(); ++c) {
    const ControllerSummary& cs = s.controllers[c];
    o += std::string(c ? "," : "") + "\n    {\n      \"name\": " + JsonString(cs.name) + ",\n";
    o += "      \"samples\": " + std::to_string(cs.samples) + ",\n";
    o += "      \"completed\": " + std::to_string(cs.completed) + ",\n";
    o += "      \"completion_rate\": " + JsonNumber(cs.completion_rate) + ",\n";
    o += "      \"completion_rate_ci95\": " + JsonInterval(cs.rate_ci_low, cs.rate_ci_high) +
         ",\n      \"divergences\": {";
    for (std::size_t k = 0; k < cs.divergences.size(); ++k)
      o += (k ? ", " : "") + JsonString(cs.divergences[k].first) + ": " +
           std::to_string(cs.divergences[k].second);
    o += "},\n      \"metrics\": {";
    for (std::size_t m = 0; m < cs.metrics.size(); ++m) {
      const MetricSummary& ms = cs.metrics[m];
      o += std::string(m ? "," : "") + "\n        " + JsonString(ms.name) +
           ": {\"n\": " + std::to_string(ms.n) + ", \"missing\": " + std::to_string(ms.missing);
      const std::pair<const char*, const Estimate*> fields[] = {
          {"median", &ms.median}, {"p5", &ms.p5}, {"p95", &ms.p95}};
      for (const auto& [name, e] : fields)
        o += std::string(", \"") + name + "\": " + JsonNumber(e->value) + ", \"" + name +
             "_ci95\": " + JsonInterval(e->ci_low, e->ci_high);
      o += "}";
    }
    o += cs.metrics.empty() ? "}\n    }" : "\n      }\n    }";
  }
  o += s.controllers.empty() ? "],\n" : "\n  ],\n";
  o += "  \"paired\": [";
  for (std::size_t i = 0; i < s.paired.size(); ++i) {
    const PairedComparison& p = s.paired[i];
    o += std::string(i ? "," : "") + "\n    {\"a\": " + JsonString(p.a) +
         ", \"b\": " + JsonString(p.b) + ", \"metric\": " + JsonString(p.metric) +
         ", \"a_wins\": " + std::to_string(p.a_wins) + ", \"b_wins\": " + std::to_string(p.b_wins) +
         ", \"ties\": " + std::to_string(p.ties) + ", \"a_win_rate\": " + JsonNumber(p.a_win_rate) +
         ", \"b_win_rate\": " + JsonNumber(p.b_win_rate) + "}";
  }
  o += s.paired.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return o;
}

std::string SummaryTable(const SweepSummary& s, const SweepSpec& spec) {
  std::size_t name_w = 12;
  for (const ControllerSummary& c : s.controllers) name_w = std::max(name_w, c.name.size() + 2);
  for (const std::string& m : spec.compare) name_w = std::max(name_w, m.size() + 2);
  std::string o = "Sweep " + s.scenario + ": " + std::to_string(s.samples) + " samples, seed " +
                  std::to_string(spec.seed) + ", every controller on the same samples\n\n";
  o +=
      Pad("controller", name_w) + Pad("completed", 14) + Pad("rate [95% CI]", 26) + "divergences\n";
  for (const ControllerSummary& c : s.controllers) {
    std::string div;
    for (const auto& [reason, count] : c.divergences)
      if (count > 0) div += (div.empty() ? "" : ", ") + reason + " " + std::to_string(count);
    o += Pad(c.name, name_w) +
         Pad(std::to_string(c.completed) + "/" + std::to_string(c.samples), 14) +
         Pad(Fixed(100.0 * c.completion_rate, "%.1f") + " % [" +
                 Fixed(100.0 * c.rate_ci_low, "%.1f") + ", " +
                 Fixed(100.0 * c.rate_ci_high, "%.1f") + "]",
             26) +
         (div.empty() ? "-" : div) + "\n";
  }
  const std::string ci = spec.bootstrap > 0 ? " [95% CI]" : "";
  for (const std::string& metric : spec.compare) {
    o += "\n" + Pad(metric, name_w) + Pad("n", 7) + Pad("median" + ci, 34) + Pad("p5" + ci, 34) +
         "p95" + ci + "\n";
    for (const ControllerSummary& c : s.controllers) {
      for (const MetricSummary& m : c.metrics) {
        if (m.name != metric) continue;
        o += Pad(c.name, name_w) + Pad(std::to_string(m.n), 7) + Pad(EstimateText(m.median), 34) +
             Pad(EstimateText(m.p5), 34) + EstimateText(m.p95) + "\n";
      }
    }
  }
  if (!s.paired.empty()) {
    o += "\nPaired win rates (same samples; lower is better; a diverged run loses):\n";
    const std::size_t metric_w = name_w;
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const PairedComparison& p : s.paired)
      if (std::find(pairs.begin(), pairs.end(), std::make_pair(p.a, p.b)) == pairs.end())
        pairs.emplace_back(p.a, p.b);
    o += Pad("metric", metric_w);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const std::string head = pairs[i].first + " vs " + pairs[i].second;
      o += i + 1 < pairs.size() ? Pad(head, 26) : head;
    }
    o += "\n";
    for (const std::string& metric : spec.compare) {
      o += Pad(metric, metric_w);
      std::string row;
      for (const auto& [a, b] : pairs)
        for (const PairedComparison& p : s.paired)
          if (p.a == a && p.b == b && p.metric == metric)
            row += Pad(Fixed(100.0 * p.a_win_rate, "%.1f") + " % / " +
                           Fixed(100.0 * p.b_win_rate, "%.1f") + " %",
                       26);
      while (!row.empty() && row.back() == ' ') row.pop_back();
      o += row + "\n";
    }
  }
  return o;
}

}  // namespace quadsmc::sweep
