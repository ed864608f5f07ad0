// `quadsmc tune`: plan, candidate costs, the history and its resume, the outputs
// (docs/tuning.md).
#include "quadsmc/tune/tuner.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

#include "quadsmc/simulation/lanes.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "quadsmc/simulation/simulation.hpp"
#include "quadsmc/stability/stability_analysis.hpp"
#include "quadsmc/sweep/sweep.hpp"

namespace quadsmc {

template <>
std::span<const EnumEntry<tune::EvaluationStatus>> EnumTable() {
  static constexpr std::array<EnumEntry<tune::EvaluationStatus>, 4> kTable = {{
      {tune::EvaluationStatus::kFlown, "flown", "every flight completed"},
      {tune::EvaluationStatus::kDiverged, "diverged", "a flight diverged"},
      {tune::EvaluationStatus::kRejected, "rejected", "a constraint rejected it, not flown"},
      {tune::EvaluationStatus::kInvalid, "invalid", "the scenario rejects these gains together"},
  }};
  return kTable;
}

}  // namespace quadsmc

namespace quadsmc::tune {
namespace {

namespace fs = std::filesystem;
using scenario::ScenarioError;
using sweep::CsvCell;
using sweep::JsonString;
using sweep::NumberText;

constexpr const char* kFormat = "quadsmc-tune-1";
constexpr const char* kSetupName = "tune-setup.json";
constexpr const char* kHistoryName = "history.csv";

std::string ReadFileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw scenario::IoError("cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs fn(0..count-1) on `threads` threads; every index's result goes to its own slot, so the
/// order of completion never shows. The first exception is rethrown after all threads stop.
template <class Fn>
void ParallelFor(std::size_t count, unsigned threads, Fn fn) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, count));
  if (threads <= 1) {
    for (std::size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < count; i = next++) {
        try {
          fn(i);
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          next = count;
        }
      }
    });
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

const AnyControllerConfig& FindController(const scenario::Scenario& s, std::string_view name) {
  for (const AnyControllerConfig& c : s.controllers)
    if (ControllerName(c) == name) return c;
  throw TuneUsageError("tune: the scenario has no controller " + std::string(name));
}

/// The scenario of sample `sample` (the [sweep] draws, when robust) with `gains` set.
scenario::Scenario CandidateScenario(const TunePlan& plan, const std::vector<GainSpec>& specs,
                                     const std::vector<double>& gains, std::uint64_t sample) {
  toml::table t = plan.effective;
  if (plan.sweep)
    for (const sweep::Assignment& a : sweep::DrawSample(*plan.sweep, sample))
      scenario::ApplyOverride(t, a.key, a.toml_text);
  for (std::size_t i = 0; i < specs.size(); ++i)
    scenario::ApplyOverride(t, specs[i].key, sweep::TomlFloatText(gains[i]));
  return scenario::ScenarioFromTable(t, plan.source);
}

/// The constraints that `controller` at these gains fails, by name ("" when it meets all).
std::vector<std::string> FailedConstraints(const TunePlan& plan, const scenario::Scenario& s,
                                           std::string_view controller) {
  stability::StabilityOptions options;
  options.run_closed_loop = false;
  options.simulate_reduced = false;
  const stability::StabilityReport report =
      stability::AnalyzeStability(s.simulation, {FindController(s, controller)}, options);
  const stability::ControllerReport& cr = report.controllers.front();
  bool robust = cr.applicable, positive = cr.applicable, bounded = cr.applicable;
  for (const stability::ChannelReport& ch : cr.channels) {
    const auto& axes = plan.spec.constraint_axes;
    if (std::find(axes.begin(), axes.end(), ch.axis) == axes.end()) continue;
    for (const stability::FrozenPointReport& p : ch.points) {
      robust = robust && p.robustness.sufficient_met;
      positive = positive && p.lyapunov.p_positive_definite;
      bounded = bounded && p.lyapunov.convergence_time.has_value() &&
                *p.lyapunov.convergence_time <= plan.spec.max_reaching_time;
    }
  }
  std::vector<std::string> failed;
  for (Constraint c : plan.spec.constraints) {
    const bool met = c == Constraint::kSuperTwistingRobustness    ? robust
                     : c == Constraint::kLyapunovPositiveDefinite ? positive
                                                                  : bounded;
    if (!met) failed.emplace_back(EnumName(c));
  }
  return failed;
}

/// The statistic of the samples' costs.
double Aggregate(const TuneSpec& spec, std::vector<double> costs) {
  if (costs.size() == 1) return costs.front();
  std::sort(costs.begin(), costs.end());
  const double n = static_cast<double>(costs.size());
  switch (spec.statistic) {
    case Statistic::kQuantile: {
      const auto k = static_cast<std::size_t>(std::ceil(spec.level * n));
      return costs[std::clamp<std::size_t>(k, 1, costs.size()) - 1];
    }
    case Statistic::kCvar: {
      const auto k = std::clamp<std::size_t>(
          static_cast<std::size_t>(std::ceil((1.0 - spec.level) * n)), 1, costs.size());
      double sum = 0.0;
      for (std::size_t i = costs.size() - k; i < costs.size(); ++i) sum += costs[i];
      return sum / static_cast<double>(k);
    }
    default: {
      double sum = 0.0;  // in sample order after the sort: the same bits for every thread count
      for (double c : costs) sum += c;
      return sum / n;
    }
  }
}

sweep::RunOutcome OutcomeOf(const TunePlan& plan, const RunResult& run) {
  sweep::RunOutcome o;
  o.status = run.status;
  o.reason = run.reason;
  o.end_time = run.end_time;
  o.metrics.assign(plan.metrics.names.size(), std::numeric_limits<double>::quiet_NaN());
  if (run.completed()) plan.metrics.Extract(run.metrics, o.metrics.data());
  return o;
}

sweep::RunOutcome Fly(const TunePlan& plan, const scenario::Scenario& s,
                      std::string_view controller) {
  SimulationConfig sim = s.simulation;
  sim.keep_log = false;  // metrics online, no log
  return OutcomeOf(plan, Simulate(sim, FindController(s, controller)));
}

/// Whether the [sweep] draws can change a controller: then two samples may differ in more than
/// the plant and the disturbance, and each flies alone.
bool SweepDrawsAController(const TunePlan& plan) {
  if (!plan.sweep) return false;
  auto touches = [](const std::string& key) { return key.rfind("controllers", 0) == 0; };
  for (const sweep::ParameterSpec& p : plan.sweep->parameters)
    if (touches(p.key)) return true;
  for (const sweep::GridAxis& g : plan.sweep->grid)
    if (touches(g.key)) return true;
  return false;
}

/// The flights of one candidate's samples (`scenarios`), in order: in SIMD lanes when every one
/// may share a batch with the first (the same results as alone, bit for bit), else alone.
std::vector<sweep::RunOutcome> FlySamples(const TunePlan& plan,
                                          const std::vector<scenario::Scenario>& scenarios,
                                          std::string_view controller, int lanes,
                                          bool controllers_shared) {
  std::vector<sweep::RunOutcome> out;
  const SimulationConfig& first = scenarios.front().simulation;
  const AnyControllerConfig& c = FindController(scenarios.front(), controller);
  bool together = lanes > 1 && scenarios.size() > 1 && controllers_shared &&
                  LaneIneligibility(first, c).empty();
  for (std::size_t i = 1; together && i < scenarios.size(); ++i)
    together = LaneIneligibility(scenarios[i].simulation, c).empty() &&
               LaneMismatch(first, scenarios[i].simulation).empty();
  if (!together) {
    for (const scenario::Scenario& s : scenarios) out.push_back(Fly(plan, s, controller));
    return out;
  }
  std::vector<SimulationConfig> sims;
  for (const scenario::Scenario& s : scenarios) sims.push_back(s.simulation);
  for (const RunResult& r : FlyInLanes(sims, std::get<ControllerConfig>(c), lanes))
    out.push_back(OutcomeOf(plan, r));
  return out;
}

// ---------------------------------------------------------------------------------------------
// history.csv

std::string HistoryHeader(const std::vector<GainSpec>& gains) {
  std::string h = "evaluation,status,cost,diverged,reason";
  for (const GainSpec& g : gains) h += "," + CsvCell(g.key);
  return h;
}

std::string HistoryRow(const Evaluation& e) {
  std::string row = std::to_string(e.index) + "," + std::string(EnumName(e.status)) + "," +
                    NumberText(e.cost) + "," + std::to_string(e.diverged) + "," + CsvCell(e.reason);
  for (double g : e.gains) row += "," + NumberText(g);
  return row + "\n";
}

/// The evaluations of a history file; a last line without its newline (torn by a kill) is not
/// read back, and `valid_bytes` ends before it.
std::vector<Evaluation> ReadHistory(const fs::path& path, const std::vector<GainSpec>& gains,
                                    std::size_t* valid_bytes) {
  const std::string text = ReadFileText(path);
  const std::string header = HistoryHeader(gains);
  std::vector<Evaluation> out;
  *valid_bytes = 0;
  const std::size_t first = text.find('\n');
  if (first == std::string::npos) {
    if (!(header + "\n").starts_with(text))
      throw TuneUsageError(path.string() + " is not a history of this tuning");
    return out;
  }
  if (text.substr(0, first) != header)
    throw TuneUsageError(path.string() + " has the header '" + text.substr(0, first) +
                         "', not this tuning's '" + header + "'");
  std::size_t pos = first + 1;
  *valid_bytes = pos;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // torn: flown again
    const std::string line = text.substr(pos, end - pos);
    const std::string where = path.string() + " row " + std::to_string(out.size() + 1);
    const std::vector<std::string> cells = sweep::SplitCsvLine(line);
    if (cells.size() != 5 + gains.size())
      throw TuneUsageError(where + ": " + std::to_string(cells.size()) + " cells, not " +
                           std::to_string(5 + gains.size()));
    Evaluation e;
    try {
      e.index = std::stoull(cells[0]);
      const auto status = EnumFromName<EvaluationStatus>(cells[1]);
      if (!status) throw std::invalid_argument("status " + cells[1]);
      e.status = *status;
      e.cost = sweep::ParseNumber(cells[2]);
      e.diverged = std::stoull(cells[3]);
      e.reason = cells[4];
      for (std::size_t i = 0; i < gains.size(); ++i) e.gains.push_back(sweep::ParseNumber(cells[5 + i]));
    } catch (const std::exception& x) {
      throw TuneUsageError(where + " does not parse (" + x.what() + "): edited by hand?");
    }
    if (e.index != out.size())
      throw TuneUsageError(where + " is evaluation " + cells[0] + ", not " +
                           std::to_string(out.size()));
    out.push_back(std::move(e));
    pos = end + 1;
    *valid_bytes = pos;
  }
  return out;
}

class HistoryWriter {
 public:
  explicit HistoryWriter(const fs::path& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "ab");
    if (file_ == nullptr)
      throw scenario::IoError("cannot open " + path.string() + ": " + std::strerror(errno));
  }
  ~HistoryWriter() { std::fclose(file_); }
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;
  void Append(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0)
      throw scenario::IoError("cannot append to " + path_.string());
  }

 private:
  fs::path path_;
  std::FILE* file_ = nullptr;
};

/// Thrown by the ledger to end an optimiser that asks for more new points than its budget.
struct BudgetSpent {};
/// Thrown by the ledger when the test hook's evaluation limit is reached.
struct StopRequested {};

/// Every cost an optimiser asks for goes through here: answered from earlier requests (the same
/// point twice), from the history being resumed, or flown (a batch at once) and appended.
class Ledger {
 public:
  Ledger(const TunePlan& plan, ControllerTuning& tuning, std::vector<Evaluation> replay,
         HistoryWriter& writer, unsigned threads, std::uint64_t* stop_budget,
         const TuneOptions& options, std::size_t index, std::size_t count)
      : plan_(plan), t_(tuning), replay_(std::move(replay)), writer_(writer), threads_(threads),
        stop_budget_(stop_budget), options_(options), index_(index), count_(count) {}

  std::vector<double> Costs(const std::vector<std::vector<double>>& points) {
    std::vector<double> costs(points.size());
    std::vector<std::vector<double>> fresh;
    std::vector<std::size_t> fresh_at;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::vector<double> gains = GainsAt(t_.gains, points[i]);
      if (const auto* seen = Seen(gains)) {
        costs[i] = seen->cost;
        continue;
      }
      if (Used() >= plan_.spec.budget) throw BudgetSpent{};
      if (t_.history.size() < replay_.size()) {
        const Evaluation& r = replay_[t_.history.size()];
        if (!SameBits(r.gains, gains))
          throw TuneUsageError(
              "history.csv of " + t_.controller + ": evaluation " + std::to_string(r.index) +
              " holds other gains than this tuning asks for (edited, or another build): remove "
              "the folder to start over");
        Record(r);
        ++t_.resumed;
        costs[i] = r.cost;
        continue;
      }
      fresh.push_back(gains);
      fresh_at.push_back(i);
      // Reserve the index so that a repeat within this batch is answered by it.
      pending_.push_back(gains);
    }
    if (!fresh.empty()) Fly(fresh, fresh_at, costs);
    Report();
    return costs;
  }

  std::uint64_t Used() const { return t_.history.size() + pending_.size(); }
  /// The last progress report of the controller.
  void Finish() const { Report(true); }

 private:
  const Evaluation* Seen(const std::vector<double>& gains) const {
    for (const Evaluation& e : t_.history)
      if (SameBits(e.gains, gains)) return &e;
    return nullptr;
  }
  static bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
  }
  void Record(const Evaluation& e) {
    t_.history.push_back(e);
    if (e.cost < t_.history[t_.best].cost) t_.best = t_.history.size() - 1;
  }

  void Fly(const std::vector<std::vector<double>>& fresh, const std::vector<std::size_t>& at,
           std::vector<double>& costs) {
    pending_.clear();
    std::size_t n = fresh.size();
    if (*stop_budget_ != 0 && n >= *stop_budget_) n = *stop_budget_;
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::vector<double>> batch(fresh.begin(), fresh.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<Evaluation> done =
        EvaluateCandidates(plan_, t_.controller, batch, threads_, options_.lanes);
    elapsed_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (std::size_t i = 0; i < n; ++i) {
      // A repeat inside the batch was reserved twice: record it once.
      if (const auto* seen = Seen(done[i].gains)) {
        costs[at[i]] = seen->cost;
        continue;
      }
      done[i].index = t_.history.size();
      writer_.Append(HistoryRow(done[i]));
      Record(done[i]);
      costs[at[i]] = done[i].cost;
    }
    if (*stop_budget_ != 0) {
      *stop_budget_ -= n;
      if (*stop_budget_ == 0) throw StopRequested{};
    }
  }

  void Report(bool finished = false) const {
    if (!options_.on_progress) return;
    TuneProgress p;
    p.controller = t_.controller;
    p.controller_index = index_;
    p.controller_count = count_;
    p.done = t_.history.size();
    p.budget = plan_.spec.budget;
    p.resumed = t_.resumed;
    p.best = t_.history.empty() ? 0.0 : t_.history[t_.best].cost;
    p.elapsed_s = elapsed_;
    p.finished = finished;
    options_.on_progress(p);
  }

  const TunePlan& plan_;
  ControllerTuning& t_;
  std::vector<Evaluation> replay_;
  HistoryWriter& writer_;
  unsigned threads_;
  std::uint64_t* stop_budget_;
  const TuneOptions& options_;
  std::size_t index_, count_;
  std::vector<std::vector<double>> pending_;
  double elapsed_ = 0.0;
};

std::string SetupJson(const TunePlan& plan) {
  std::string overrides = "[";
  for (std::size_t i = 0; i < plan.overrides.size(); ++i)
    overrides += (i ? ", " : "") + JsonString(plan.overrides[i]);
  return std::string("{\n  \"format\": \"") + kFormat + "\",\n  \"scenario\": " +
         JsonString(plan.base.name) + ",\n  \"tune_hash\": " + JsonString(plan.hash) +
         ",\n  \"source\": " + JsonString(plan.source) + ",\n  \"overrides\": " + overrides +
         "],\n  \"scenario_text\": " + JsonString(plan.source_text) + "\n}\n";
}

/// Creates `out` with its setup file, or checks that the one there is of this tuning.
void PrepareFolder(const TunePlan& plan, const fs::path& out) {
  const fs::path setup = out / kSetupName;
  std::error_code ec;
  if (fs::exists(setup, ec)) {
    const std::string text = ReadFileText(setup);
    if (text.find("\"tune_hash\": " + JsonString(plan.hash)) == std::string::npos)
      throw TuneUsageError(out.string() + " holds another tuning (its " + kSetupName +
                           " has another tune_hash than " + plan.hash +
                           "): use another --out folder, or remove it to start over");
    return;
  }
  if (fs::exists(out, ec) && !fs::is_empty(out, ec))
    throw TuneUsageError(out.string() + " exists and holds no " + kSetupName +
                         ": use another --out folder, or remove it");
  fs::create_directories(out, ec);
  if (ec) throw scenario::IoError("cannot create " + out.string() + ": " + ec.message());
  scenario::WriteFileAtomically(out, kSetupName, SetupJson(plan));
}

ComparisonRun CompareOnScenario(const TunePlan& plan, const ControllerTuning& t,
                                const std::vector<double>& gains) {
  toml::table table = plan.effective;
  for (std::size_t i = 0; i < t.gains.size(); ++i)
    scenario::ApplyOverride(table, t.gains[i].key, sweep::TomlFloatText(gains[i]));
  const scenario::Scenario s = scenario::ScenarioFromTable(table, plan.source);
  ComparisonRun r;
  r.outcome = Fly(plan, s, t.controller);
  r.cost = FlightCost(plan, r.outcome, s.simulation.duration);
  return r;
}

void Tally(ControllerTuning& t) {
  t.rejected.clear();
  t.diverged.clear();
  t.invalid = 0;
  t.clipped = 0;
  for (const Evaluation& e : t.history) {
    if (e.status == EvaluationStatus::kRejected) {
      std::size_t pos = 0;
      while (pos <= e.reason.size()) {
        const std::size_t end = std::min(e.reason.find(';', pos), e.reason.size());
        ++t.rejected[e.reason.substr(pos, end - pos)];
        pos = end + 1;
      }
    } else if (e.status == EvaluationStatus::kDiverged) {
      const std::string reason = e.reason.substr(0, e.reason.find(' '));
      t.diverged[reason] += e.diverged;
    } else if (e.status == EvaluationStatus::kInvalid) {
      ++t.invalid;
    } else if (e.reason.starts_with("cut to the penalty")) {
      ++t.clipped;
    }
  }
}

std::string TunedToml(const TunePlan& plan, const std::vector<ControllerTuning>& tunings) {
  toml::table table = plan.effective;
  for (const ControllerTuning& t : tunings)
    for (std::size_t i = 0; i < t.gains.size(); ++i)
      scenario::ApplyOverride(table, t.gains[i].key,
                              sweep::TomlFloatText(t.history[t.best].gains[i]));
  scenario::ApplyOverride(table, "name", "\"" + plan.base.name + "-tuned\"");
  const scenario::Scenario s = scenario::ScenarioFromTable(table, plan.source);
  return "# " + plan.base.name + " with the gains `quadsmc tune` found (" + plan.source +
         ", tune hash " + plan.hash + "); run it with quadsmc run.\n" +
         scenario::ScenarioToToml(s);
}

}  // namespace

std::string_view EvaluationStatusName(EvaluationStatus s) { return EnumName(s); }

TunePlan PlanTune(std::string_view text, std::string_view source,
                  const std::vector<std::string>& overrides) {
  TunePlan plan;
  plan.source = std::string(source);
  plan.source_text = std::string(text);
  plan.overrides = overrides;
  toml::table table = scenario::ParseScenarioText(text, source);
  for (const std::string& o : overrides) scenario::ApplyOverrideAssignment(table, o);
  const toml::node* tune_node = table.get("tune");
  if (tune_node == nullptr || !tune_node->is_table())
    throw ScenarioError(plan.source + ": error: tune: must be a table ([tune])", plan.source, 0, 0,
                        "tune", tune_node == nullptr ? "(missing)" : "", "a [tune] table");
  const toml::table& tune_table = *tune_node->as_table();
  plan.base = scenario::ScenarioFromTable(table, source);

  const std::string effective_text = scenario::ScenarioToToml(plan.base);
  plan.effective = sweep::EffectiveTable(effective_text, plan.source);

  plan.metrics = sweep::MetricLayout::ForSimulation(plan.base.simulation);
  std::vector<std::string> names;
  for (const AnyControllerConfig& c : plan.base.controllers) names.push_back(ControllerName(c));
  const toml::node* sweep_node = table.get("sweep");
  plan.spec = ParseTuneSpec(tune_table, plan.effective, source, plan.metrics.names, names,
                            sweep_node != nullptr);
  std::string sweep_text;
  if (plan.spec.samples > 0) {
    sweep::SweepSpec sw =
        sweep::ParseSweepSpec(*sweep_node->as_table(), plan.effective, source, plan.metrics.names);
    if (plan.spec.samples > sw.samples)
      throw ScenarioError(plan.source + ": error: tune.samples = " +
                              std::to_string(plan.spec.samples) + ": must be at most sweep.samples (" +
                              std::to_string(sw.samples) + ")",
                          plan.source, 0, 0, "tune.samples", std::to_string(plan.spec.samples),
                          "at most sweep.samples");
    sweep_text = sw.ToToml();
    plan.sweep = std::move(sw);
  }
  // A constraint is from `quadsmc stability`: it must apply to the controllers it judges.
  if (!plan.spec.constraints.empty())
    for (const std::string& c : plan.spec.controllers) {
      stability::StabilityOptions options;
      options.run_closed_loop = false;
      options.simulate_reduced = false;
      const auto report = stability::AnalyzeStability(plan.base.simulation,
                                                      {FindController(plan.base, c)}, options);
      if (!report.controllers.front().applicable)
        throw ScenarioError(plan.source + ": error: tune.constraints: do not apply to controller " +
                                c + " (" + report.controllers.front().not_applicable_reason + ")",
                            plan.source, 0, 0, "tune.constraints", "",
                            "constraints only for super-twisting controllers (sosmc, asosmc)");
    }
  plan.hash = scenario::Fnv1a64Hex(std::string(kFormat) + "\n" + effective_text + "\n" +
                                   sweep_text + "\n" + plan.spec.ToToml());
  return plan;
}

TunePlan PlanTuneFile(const fs::path& path, const std::vector<std::string>& overrides) {
  return PlanTune(sweep::ReadScenarioText(path), path.string(), overrides);
}

double FlightCost(const TunePlan& plan, const sweep::RunOutcome& run, double duration) {
  const double penalty = plan.spec.penalty;
  if (!run.completed()) return penalty * (2.0 - std::clamp(run.end_time / duration, 0.0, 1.0));
  double cost = 0.0;
  for (const ObjectiveTerm& t : plan.spec.objective) {
    const double m = run.metrics[t.column];
    if (!std::isfinite(m)) return 2.0 * penalty;
    cost += t.weight * m;
  }
  return std::min(cost, penalty);
}

std::vector<double> GainsAt(const std::vector<GainSpec>& gains, const std::vector<double>& unit) {
  const std::vector<double> start = StartPoint(gains);
  std::vector<double> out(gains.size());
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const GainSpec& g = gains[i];
    const double u = std::clamp(unit[i], 0.0, 1.0);
    if (unit[i] == start[i]) {
      out[i] = g.start;  // the scenario's value exactly, not its image through log and exp
    } else if (g.scale == GainScale::kLog) {
      out[i] = std::clamp(g.min * std::exp(u * std::log(g.max / g.min)), g.min, g.max);
    } else {
      out[i] = std::clamp(g.min + u * (g.max - g.min), g.min, g.max);
    }
  }
  return out;
}

std::vector<double> StartPoint(const std::vector<GainSpec>& gains) {
  std::vector<double> u(gains.size());
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const GainSpec& g = gains[i];
    u[i] = g.scale == GainScale::kLog ? std::log(g.start / g.min) / std::log(g.max / g.min)
                                      : (g.start - g.min) / (g.max - g.min);
    u[i] = std::clamp(u[i], 0.0, 1.0);
  }
  return u;
}

std::vector<Evaluation> EvaluateCandidates(const TunePlan& plan, std::string_view controller,
                                           const std::vector<std::vector<double>>& candidates,
                                           unsigned threads, int lanes) {
  const std::vector<GainSpec> specs = plan.spec.GainsOf(controller);
  const int lane_count = lanes == 0 ? AutoLanes() : lanes;
  const std::uint64_t samples = std::max<std::uint64_t>(1, plan.spec.samples);
  std::vector<Evaluation> out(candidates.size());
  // First the checks that need no flight: the scenario's validation and the constraints.
  std::vector<char> fly(candidates.size(), 1);
  ParallelFor(candidates.size(), threads, [&](std::size_t c) {
    Evaluation& e = out[c];
    e.gains = candidates[c];
    try {
      const scenario::Scenario s = CandidateScenario(plan, specs, e.gains, 0);
      if (!plan.spec.constraints.empty()) {
        const std::vector<std::string> failed = FailedConstraints(plan, s, controller);
        for (const std::string& f : failed) e.reason += (e.reason.empty() ? "" : ";") + f;
        if (!failed.empty()) {
          e.status = EvaluationStatus::kRejected;
          e.cost = 2.0 * plan.spec.penalty;
          fly[c] = 0;
        }
      }
    } catch (const ScenarioError& x) {
      e.status = EvaluationStatus::kInvalid;
      e.cost = 2.0 * plan.spec.penalty;
      e.reason = x.what();
      fly[c] = 0;
    }
  });
  // Then every (candidate, sample) flight as one flat job list, in chunks of up to one lane
  // batch of a candidate's consecutive samples.
  std::vector<std::pair<std::size_t, std::uint64_t>> jobs;
  std::vector<std::size_t> chunk_starts;
  const std::uint64_t chunk = lane_count > 1 ? static_cast<std::uint64_t>(lane_count) : 1;
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (fly[c])
      for (std::uint64_t k = 0; k < samples; ++k) {
        if (k % chunk == 0) chunk_starts.push_back(jobs.size());
        jobs.emplace_back(c, k);
      }
  chunk_starts.push_back(jobs.size());
  const bool controllers_shared = !SweepDrawsAController(plan);
  std::vector<sweep::RunOutcome> runs(jobs.size());
  std::vector<double> durations(jobs.size());
  ParallelFor(chunk_starts.size() - 1, threads, [&](std::size_t b) {
    std::vector<scenario::Scenario> scenarios;
    for (std::size_t j = chunk_starts[b]; j < chunk_starts[b + 1]; ++j) {
      scenarios.push_back(CandidateScenario(plan, specs, out[jobs[j].first].gains, jobs[j].second));
      durations[j] = scenarios.back().simulation.duration;
    }
    std::vector<sweep::RunOutcome> flown =
        FlySamples(plan, scenarios, controller, lane_count, controllers_shared);
    for (std::size_t i = 0; i < flown.size(); ++i) runs[chunk_starts[b] + i] = std::move(flown[i]);
  });
  for (std::size_t j = 0; j < jobs.size();) {
    Evaluation& e = out[jobs[j].first];
    std::vector<double> costs;
    bool cut = false;
    for (std::uint64_t k = 0; k < samples; ++k, ++j) {
      const sweep::RunOutcome& r = runs[j];
      const double cost = FlightCost(plan, r, durations[j]);
      if (!r.completed()) {
        if (e.diverged++ == 0)
          e.reason = std::string(DivergenceReasonName(r.reason)) + " at t = " + NumberText(r.end_time) +
                     " s" + (samples > 1 ? " (sample " + std::to_string(k) + ")" : "");
      } else if (cost == plan.spec.penalty) {
        cut = true;
      }
      costs.push_back(cost);
    }
    e.status = e.diverged > 0 ? EvaluationStatus::kDiverged : EvaluationStatus::kFlown;
    if (cut && e.diverged == 0) e.reason = "cut to the penalty";
    e.cost = Aggregate(plan.spec, std::move(costs));
  }
  return out;
}

TuneOutcome RunTune(const TunePlan& plan, const TuneOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  PrepareFolder(plan, options.out);
  const unsigned threads = options.threads.value_or(plan.spec.threads);
  const std::size_t count = plan.spec.controllers.size();
  // Controllers are independent tunings: with several, each flies on its own thread (pagmo's
  // CMA-ES asks for one point at a time, so this is where the cores go); with one, its batches
  // (a swarm, a candidate's Monte Carlo samples) are spread over the threads. The test hook's
  // stop point is counted in one order, so it runs them one after another.
  const bool across = count > 1 && options.stop_after == 0;
  std::uint64_t stop_budget = options.stop_after;
  std::mutex progress_mutex;
  TuneOptions shared = options;
  if (options.on_progress)
    shared.on_progress = [&](const TuneProgress& p) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.on_progress(p);
    };
  std::vector<ControllerTuning> tunings(count);
  std::vector<char> stopped(count, 0);
  auto tune_one = [&](std::size_t ci) {
    ControllerTuning& t = tunings[ci];
    t.controller = plan.spec.controllers[ci];
    t.gains = plan.spec.GainsOf(t.controller);
    const fs::path dir = options.out / t.controller;
    const fs::path history = dir / kHistoryName;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw scenario::IoError("cannot create " + dir.string() + ": " + ec.message());
    std::vector<Evaluation> replay;
    if (fs::exists(history)) {
      std::size_t valid = 0;
      replay = ReadHistory(history, t.gains, &valid);
      fs::resize_file(history, valid, ec);  // drop a torn last line before appending
      if (ec) throw scenario::IoError("cannot truncate " + history.string() + ": " + ec.message());
    }
    HistoryWriter writer(history);
    if (replay.empty() && fs::file_size(history) == 0) writer.Append(HistoryHeader(t.gains) + "\n");
    Ledger ledger(plan, t, std::move(replay), writer, across ? 1 : threads, &stop_budget, shared,
                  ci, count);
    OptimizerSetup setup;
    setup.algorithm = plan.spec.algorithm;
    setup.start = StartPoint(t.gains);
    setup.budget = plan.spec.budget;
    setup.seed = plan.spec.seed;
    setup.population = PopulationOf(plan.spec.algorithm, plan.spec.population, t.gains.size());
    try {
      t.optimizer = Minimize(setup, [&](const std::vector<std::vector<double>>& points) {
        return ledger.Costs(points);
      });
    } catch (const BudgetSpent&) {
      t.optimizer.stop = "budget";
    } catch (const StopRequested&) {
      stopped[ci] = 1;
      return;
    }
    if (t.history.size() < t.optimizer.requested) t.optimizer.requested = t.history.size();
    ledger.Finish();
    Tally(t);
    t.before = CompareOnScenario(plan, t, t.history.front().gains);
    t.after = CompareOnScenario(plan, t, t.history[t.best].gains);
  };
  TuneOutcome outcome;
  if (across) {
    ParallelFor(count, threads, tune_one);
  } else {
    for (std::size_t ci = 0; ci < count; ++ci) {
      tune_one(ci);
      if (stopped[ci]) {
        outcome.finished = false;
        return outcome;
      }
    }
  }
  outcome.controllers = std::move(tunings);
  outcome.tuned_toml = TunedToml(plan, outcome.controllers);
  scenario::WriteFileAtomically(options.out, "tuned.toml", outcome.tuned_toml);
  scenario::WriteFileAtomically(options.out, "tune.json", TuneJson(plan, outcome));
  outcome.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return outcome;
}

namespace {

std::string RunJson(const TunePlan& plan, const ComparisonRun& r) {
  std::string s = "{\"status\": " + JsonString(RunStatusName(r.outcome.status)) +
                  ", \"reason\": " + JsonString(DivergenceReasonName(r.outcome.reason)) +
                  ", \"end_time\": " + NumberText(r.outcome.end_time) +
                  ", \"cost\": " + NumberText(r.cost) + ", \"objective_metrics\": {";
  for (std::size_t i = 0; i < plan.spec.objective.size(); ++i) {
    const double m = r.outcome.metrics[plan.spec.objective[i].column];
    s += (i ? ", " : "") + JsonString(plan.spec.objective[i].metric) + ": " +
         (std::isfinite(m) ? NumberText(m) : "null");
  }
  return s + "}}";
}

std::string GainsJson(const ControllerTuning& t, const std::vector<double>& values) {
  std::string s = "{";
  for (std::size_t i = 0; i < t.gains.size(); ++i)
    s += (i ? ", " : "") + JsonString(t.gains[i].key) + ": " + NumberText(values[i]);
  return s + "}";
}

std::string CountsJson(const std::map<std::string, std::uint64_t>& m) {
  std::string s = "{";
  bool first = true;
  for (const auto& [k, v] : m) {
    s += (first ? "" : ", ") + JsonString(k) + ": " + std::to_string(v);
    first = false;
  }
  return s + "}";
}

}  // namespace

std::string TuneJson(const TunePlan& plan, const TuneOutcome& outcome) {
  const TuneSpec& sp = plan.spec;
  std::string s = std::string("{\n  \"format\": \"") + kFormat + "\",\n  \"scenario\": " +
                  JsonString(plan.base.name) + ",\n  \"tune_hash\": " + JsonString(plan.hash) +
                  ",\n  \"algorithm\": " + JsonString(EnumName(sp.algorithm)) +
                  ",\n  \"budget\": " + std::to_string(sp.budget) +
                  ",\n  \"seed\": " + std::to_string(sp.seed) +
                  ",\n  \"samples\": " + std::to_string(sp.samples) +
                  ",\n  \"statistic\": " + JsonString(EnumName(sp.statistic)) +
                  ",\n  \"level\": " + NumberText(sp.level) +
                  ",\n  \"penalty\": " + NumberText(sp.penalty) + ",\n  \"objective\": [";
  for (std::size_t i = 0; i < sp.objective.size(); ++i)
    s += std::string(i ? ", " : "") + "{\"metric\": " + JsonString(sp.objective[i].metric) +
         ", \"weight\": " + NumberText(sp.objective[i].weight) + "}";
  s += "],\n  \"constraints\": [";
  for (std::size_t i = 0; i < sp.constraints.size(); ++i)
    s += std::string(i ? ", " : "") + JsonString(EnumName(sp.constraints[i]));
  s += "],\n  \"libraries\": " + JsonString(OptimizerLibraries()) + ",\n  \"controllers\": [";
  for (std::size_t c = 0; c < outcome.controllers.size(); ++c) {
    const ControllerTuning& t = outcome.controllers[c];
    const Evaluation& best = t.history[t.best];
    s += std::string(c ? ",\n" : "\n") + "    {\"name\": " + JsonString(t.controller) +
         ",\n     \"evaluations\": " + std::to_string(t.history.size()) +
         ", \"stop\": " + JsonString(t.optimizer.stop) +
         ",\n     \"start\": {\"cost\": " + NumberText(t.history.front().cost) +
         ", \"gains\": " + GainsJson(t, t.history.front().gains) + "}" +
         ",\n     \"best\": {\"evaluation\": " + std::to_string(best.index) +
         ", \"cost\": " + NumberText(best.cost) + ", \"status\": " +
         JsonString(EnumName(best.status)) + ", \"gains\": " + GainsJson(t, best.gains) + "}" +
         ",\n     \"rejected\": " + CountsJson(t.rejected) +
         ", \"diverged_flights\": " + CountsJson(t.diverged) +
         ", \"invalid\": " + std::to_string(t.invalid) +
         ", \"cut_to_penalty\": " + std::to_string(t.clipped) +
         ",\n     \"comparison\": {\"start\": " + RunJson(plan, t.before) +
         ",\n                    \"tuned\": " + RunJson(plan, t.after) + "}}";
  }
  return s + "\n  ]\n}\n";
}

fs::path DefaultTuneDirectory(const TunePlan& plan) {
  return fs::path("out") / (plan.base.name + "-tune");
}

}  // namespace quadsmc::tune
