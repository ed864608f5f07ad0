// Sweep plan, per-sample runs, the thread pool, the journal, shards and merge (docs/sweeps.md).
#include "quadsmc/sweep/sweep.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "quadsmc/simulation/lanes.hpp"
#include "quadsmc/sweep/random.hpp"

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;
using scenario::ScenarioError;

constexpr const char* kJournalName = "journal.csv";
constexpr const char* kManifestName = "sweep.json";
constexpr const char* kManifestFormat = "quadsmc-sweep-1";

ScenarioError PlainError(std::string_view source, const std::string& key, const std::string& value,
                         const std::string& allowed, const std::string& detail) {
  std::string msg = std::string(source) + ": error: " + key + " = " + value;
  if (!allowed.empty()) msg += ": must be " + allowed;
  if (!detail.empty()) msg += (allowed.empty() ? ": " : "; ") + detail;
  return ScenarioError(msg, std::string(source), 0, 0, key, value, allowed);
}

std::string ReadFileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SweepIoError("cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SweepIoError("cannot read " + path.string());
  return ss.str();
}

std::string Hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

/// A journal line: the samples.csv row and the FNV-1a 64 of the row, so a line torn by a kill
/// in the middle of a write is recognised and dropped.
std::string JournalLine(const TableLayout& layout, const SampleResult& r) {
  const std::string row = layout.FormatRow(r);
  return row + "," + Hex16(StreamOfName(row)) + "\n";
}

/// The row of a journal line (without its newline) when its checksum is right.
std::optional<std::string_view> JournalRow(std::string_view line) {
  const std::size_t comma = line.rfind(',');
  if (comma == std::string_view::npos || line.size() - comma != 17) return std::nullopt;
  const std::string_view row = line.substr(0, comma);
  if (Hex16(StreamOfName(row)) != line.substr(comma + 1)) return std::nullopt;
  return row;
}

/// The results of a sample read back must be the ones this plan would draw (a guard against a
/// journal or shard file edited by hand or written by another build).
void CheckReadBack(const SweepPlan& plan, const SampleResult& r, const std::string& where) {
  if (r.index >= plan.spec.samples)
    throw SweepUsageError(where + ": sample " + std::to_string(r.index) +
                          " is beyond this sweep's " + std::to_string(plan.spec.samples) +
                          " samples");
  bool same = r.seed == SampleSeed(plan.spec.seed, r.index);
  const std::vector<Assignment> draws = DrawSample(plan.spec, r.index);
  same = same && draws.size() == r.drawn.size();
  for (std::size_t i = 0; same && i < draws.size(); ++i) same = draws[i].cell == r.drawn[i];
  if (!same)
    throw SweepUsageError(where + ": sample " + std::to_string(r.index) +
                          " does not hold the seed and values this sweep draws for it (another "
                          "sweep, or an edited file)");
}

/// The lines of `text` from `pos` on (a last line without its newline counts).
std::uint64_t LinesFrom(std::string_view text, std::size_t pos) {
  if (pos >= text.size()) return 0;
  const std::string_view rest = text.substr(pos);
  return static_cast<std::uint64_t>(std::count(rest.begin(), rest.end(), '\n')) +
         (rest.back() == '\n' ? 0 : 1);
}

/// Reads the journal; returns the finished samples and the byte length of its valid prefix, and
/// in `drop` the rows after it that were not read back.
std::vector<SampleResult> ReadJournal(const SweepPlan& plan, const Shard& shard,
                                      const fs::path& path, std::uint64_t* valid_bytes,
                                      JournalDrop* drop) {
  const std::string text = ReadFileText(path);
  const std::string identity = JournalIdentity(plan, shard);
  const std::string header = plan.layout.Header();
  std::vector<SampleResult> out;
  *valid_bytes = 0;
  const std::size_t l1 = text.find('\n');
  const std::size_t l2 = l1 == std::string::npos ? l1 : text.find('\n', l1 + 1);
  if (l2 == std::string::npos) {
    // Killed while the first two lines were written: a journal with nothing in it.
    if (!(identity + "\n" + header + "\n").starts_with(text))
      throw SweepUsageError(path.string() +
                            " is not a journal of this sweep and shard; use "
                            "another --out folder, or remove it to start over");
    return out;
  }
  if (std::string_view(text).substr(0, l1) != identity ||
      std::string_view(text).substr(l1 + 1, l2 - l1 - 1) != header) {
    const std::string first = text.substr(0, std::min<std::size_t>(l1, 120));
    throw SweepUsageError(path.string() + " belongs to another sweep or shard (it starts '" +
                          first + "'; this one is '" + identity +
                          "'): use another --out folder, or remove it to start over");
  }
  std::size_t pos = l2 + 1;
  *valid_bytes = pos;
  std::vector<bool> seen(plan.spec.samples, false);
  std::uint64_t line_no = 2;
  while (pos < text.size()) {
    ++line_no;
    auto stop = [&](std::string reason) {
      drop->rows = LinesFrom(text, pos);
      drop->first_line = line_no;
      drop->reason = std::move(reason);
    };
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      stop("has no newline (torn by a kill while it was written)");
      break;
    }
    const auto row = JournalRow(std::string_view(text).substr(pos, end - pos));
    if (!row) {
      stop("fails its checksum (torn or edited)");
      break;  // it and everything after are run again
    }
    SampleResult r;
    try {
      r = plan.layout.ParseRow(*row);
    } catch (const std::invalid_argument& e) {
      stop(std::string("does not parse: ") + e.what());
      break;
    }
    CheckReadBack(plan, r, path.string());
    if (!shard.Contains(r.index))
      throw SweepUsageError(path.string() + ": sample " + std::to_string(r.index) +
                            " is not in shard " + shard.Text());
    if (!seen[r.index]) {
      seen[r.index] = true;
      out.push_back(std::move(r));
    }
    pos = end + 1;
    *valid_bytes = pos;
  }
  return out;
}

/// The journal file, opened for appending; every Append is flushed (and fsync'ed on request).
class JournalWriter {
 public:
  JournalWriter(const fs::path& path, bool sync) : path_(path), sync_(sync) {
    file_ = std::fopen(path.c_str(), "ab");
    if (file_ == nullptr)
      throw SweepIoError("cannot open " + path.string() +
                         " for appending: " + std::strerror(errno));
  }
  ~JournalWriter() {
    if (file_ != nullptr) std::fclose(file_);
  }
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  void Append(const std::string& text) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0)
      throw SweepIoError("cannot append to " + path_.string());
    if (sync_) ::fsync(::fileno(file_));
  }

 private:
  fs::path path_;
  bool sync_;
  std::FILE* file_ = nullptr;
};

void WriteOutputs(const SweepPlan& plan, const Shard& shard, const fs::path& out,
                  const std::vector<SampleResult>& results, const SweepSummary& summary) {
  using scenario::WriteFileAtomically;
  WriteFileAtomically(out, "samples.csv", SamplesCsv(plan.layout, results));
  WriteFileAtomically(out, "summary.json", SummaryJson(summary, plan.spec));
  WriteFileAtomically(out, kManifestName, SweepManifestJson(plan, shard, results.size()));
}

}  // namespace

std::string Shard::Text() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard ParseShard(std::string_view text) {
  const std::size_t slash = text.find('/');
  auto number = [](std::string_view s, std::uint64_t* v) {
    const auto res = std::from_chars(s.data(), s.data() + s.size(), *v);
    return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
  };
  Shard s;
  const std::string t(text);
  if (slash == std::string_view::npos || !number(text.substr(0, slash), &s.index) ||
      !number(text.substr(slash + 1), &s.count))
    throw SweepUsageError("--shard " + t + ": expected i/N, e.g. 0/4 (the i-th of N slices)");
  if (s.count < 1 || s.count > kMaxSamples)
    throw SweepUsageError("--shard " + t + ": N = " + std::to_string(s.count) +
                          ", must be in [1, " + std::to_string(kMaxSamples) + "]");
  if (s.index >= s.count)
    throw SweepUsageError("--shard " + t + ": i = " + std::to_string(s.index) +
                          ", must be in [0, N - 1] = [0, " + std::to_string(s.count - 1) + "]");
  return s;
}

toml::table EffectiveTable(const std::string& effective_text, const std::string& source) {
  toml::table t = scenario::ParseScenarioText(effective_text, source + " (effective scenario)");
  // [plant] holds the vehicle keys only where the plant differs from [vehicle]; else it takes
  // them from [vehicle] (the same values the loader gives it).
  toml::table& plant = *t.emplace<toml::table>("plant").first->second.as_table();
  for (const auto& [key, value] : *t.get("vehicle")->as_table())
    if (!plant.contains(key.str())) plant.insert(key, value);
  return t;
}

SweepPlan PlanSweep(std::string_view text, std::string_view source,
                    const std::vector<std::string>& overrides) {
  SweepPlan plan;
  plan.source = std::string(source);
  plan.source_text = std::string(text);
  plan.overrides = overrides;
  toml::table table = scenario::ParseScenarioText(text, source);
  for (const std::string& o : overrides) scenario::ApplyOverrideAssignment(table, o);
  const toml::node* sweep_node = table.get("sweep");
  if (sweep_node == nullptr)
    throw PlainError(source, "sweep", "(missing)", "a [sweep] table",
                     "`quadsmc sweep` needs [sweep] samples, seed and [[sweep.vary]] or "
                     "[[sweep.grid]] entries (docs/sweeps.md)");
  if (!sweep_node->is_table()) {
    const auto& b = sweep_node->source().begin;
    throw ScenarioError(plan.source + ":" + std::to_string(b.line) + ":" +
                            std::to_string(b.column) + ": error: sweep: must be a table ([sweep])",
                        plan.source, b.line, b.column, "sweep", "", "a table");
  }
  // The scenario loader ignores [sweep] (a single run does not use it); the sweep table is read
  // in place below, so its nodes keep their file positions for messages (a copy of a toml++
  // node does not keep them).
  const toml::table& sweep_table = *sweep_node->as_table();
  plan.base = scenario::ScenarioFromTable(table, source);

  const std::string effective_text = scenario::ScenarioToToml(plan.base);
  plan.effective = EffectiveTable(effective_text, plan.source);

  plan.layout.metrics = MetricLayout::ForSimulation(plan.base.simulation);
  plan.spec = ParseSweepSpec(sweep_table, plan.effective, source, plan.layout.metrics.names);
  plan.layout.drawn_columns = plan.spec.DrawnColumns();
  for (const AnyControllerConfig& c : plan.base.controllers)
    plan.layout.controllers.push_back(ControllerName(c));
  plan.hash = scenario::Fnv1a64Hex(std::string(kManifestFormat) + "\n" + effective_text + "\n" +
                                   plan.spec.ToToml());
  return plan;
}

std::string ReadScenarioText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ScenarioError(path.string() + ": error: cannot read the file", path.string(), 0, 0, "",
                        "", "");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SweepPlan PlanSweepFile(const fs::path& path, const std::vector<std::string>& overrides) {
  return PlanSweep(ReadScenarioText(path), path.string(), overrides);
}

namespace {

/// One sample drawn and validated, ready to fly: its result row without runs, its scenario and
/// its effective table (whose controller tables decide which samples share a batch of lanes).
struct PreparedSample {
  SampleResult result;
  scenario::Scenario scenario;
  toml::table table;
};

PreparedSample PrepareSample(const SweepPlan& plan, std::uint64_t index) {
  PreparedSample p;
  SampleResult& r = p.result;
  r.index = index;
  r.seed = SampleSeed(plan.spec.seed, index);
  const std::vector<Assignment> draws = DrawSample(plan.spec, index);
  p.table = plan.effective;
  std::string values;
  for (const Assignment& a : draws) {
    scenario::ApplyOverride(p.table, a.key, a.toml_text);
    r.drawn.push_back(a.cell);
    values += (values.empty() ? "" : ", ") + a.key + " = " + a.toml_text;
  }
  try {
    p.scenario = scenario::ScenarioFromTable(p.table, plan.source);
  } catch (const ScenarioError& e) {
    throw ScenarioError(plan.source + ": error: sample " + std::to_string(index) + " (" + values +
                            ") is not a valid scenario: " + e.what() +
                            " (bound the distribution: truncated_normal, uniform)",
                        plan.source, 0, 0, e.key_path(), e.value(), e.allowed());
  }
  const scenario::Scenario& s = p.scenario;
  bool same_controllers = s.controllers.size() == plan.layout.controllers.size();
  for (std::size_t i = 0; same_controllers && i < s.controllers.size(); ++i)
    same_controllers = ControllerName(s.controllers[i]) == plan.layout.controllers[i];
  if (!same_controllers)
    throw PlainError(plan.source, "sweep", "(controllers)", "",
                     "a sweep may not rename, add or remove controllers");
  p.scenario.simulation.keep_log = false;  // metrics online, no log: fast and small
  return p;
}

RunOutcome OutcomeOf(const SweepPlan& plan, const RunResult& run) {
  RunOutcome o;
  o.status = run.status;
  o.reason = run.reason;
  o.end_time = run.end_time;
  o.metrics.assign(plan.layout.metrics.names.size(), std::numeric_limits<double>::quiet_NaN());
  if (run.completed()) plan.layout.metrics.Extract(run.metrics, o.metrics.data());
  return o;
}

/// The controller table of a sample's effective scenario (equal tables: equal controllers).
const toml::table* ControllerTable(const PreparedSample& p, std::size_t c) {
  const toml::array* a = p.table["controllers"].as_array();
  return a != nullptr && c < a->size() ? a->get(c)->as_table() : nullptr;
}

}  // namespace

SampleResult RunSample(const SweepPlan& plan, std::uint64_t index) {
  PreparedSample p = PrepareSample(plan, index);
  for (const AnyControllerConfig& c : p.scenario.controllers)
    p.result.runs.push_back(OutcomeOf(plan, Simulate(p.scenario.simulation, c)));
  return std::move(p.result);
}

std::vector<SampleResult> RunSamples(const SweepPlan& plan, std::span<const std::uint64_t> indices,
                                     int lanes) {
  std::vector<PreparedSample> prepared;
  for (std::uint64_t index : indices) prepared.push_back(PrepareSample(plan, index));
  const std::size_t n = prepared.size();
  const std::size_t controllers = plan.layout.controllers.size();
  std::vector<std::vector<RunOutcome>> runs(n, std::vector<RunOutcome>(controllers));
  for (std::size_t c = 0; c < controllers; ++c) {
    // Batches of samples that may share lanes (greedy, in sample order); the rest fly alone.
    std::vector<std::vector<std::size_t>> batches;
    for (std::size_t i = 0; i < n; ++i) {
      const SimulationConfig& sim = prepared[i].scenario.simulation;
      const AnyControllerConfig& controller = prepared[i].scenario.controllers[c];
      std::vector<std::size_t>* batch = nullptr;
      if (lanes > 1 && LaneIneligibility(sim, controller).empty()) {
        for (auto& b : batches) {
          const PreparedSample& first = prepared[b.front()];
          const toml::table *a = ControllerTable(first, c), *t = ControllerTable(prepared[i], c);
          if (static_cast<int>(b.size()) < lanes && a != nullptr && t != nullptr && *a == *t &&
              LaneMismatch(first.scenario.simulation, sim).empty()) {
            batch = &b;
            break;
          }
        }
      }
      if (batch == nullptr) batches.emplace_back();
      (batch != nullptr ? *batch : batches.back()).push_back(i);
    }
    for (const std::vector<std::size_t>& b : batches) {
      const AnyControllerConfig& controller = prepared[b.front()].scenario.controllers[c];
      if (b.size() == 1 || lanes <= 1 ||
          !LaneIneligibility(prepared[b.front()].scenario.simulation, controller).empty()) {
        for (std::size_t i : b)
          runs[i][c] = OutcomeOf(
              plan, Simulate(prepared[i].scenario.simulation, prepared[i].scenario.controllers[c]));
        continue;
      }
      std::vector<SimulationConfig> sims;
      for (std::size_t i : b) sims.push_back(prepared[i].scenario.simulation);
      const std::vector<RunResult> results =
          FlyInLanes(sims, std::get<ControllerConfig>(controller), lanes);
      for (std::size_t k = 0; k < b.size(); ++k) runs[b[k]][c] = OutcomeOf(plan, results[k]);
    }
  }
  std::vector<SampleResult> out;
  for (std::size_t i = 0; i < n; ++i) {
    prepared[i].result.runs = std::move(runs[i]);
    out.push_back(std::move(prepared[i].result));
  }
  return out;
}

std::string JournalIdentity(const SweepPlan& plan, const Shard& shard) {
  return "# quadsmc sweep journal 1; sweep " + plan.hash + "; samples " +
         std::to_string(plan.spec.samples) + "; shard " + shard.Text();
}

std::string SweepManifestJson(const SweepPlan& plan, const Shard& shard, std::uint64_t in_shard) {
  std::string overrides = "[";
  for (std::size_t i = 0; i < plan.overrides.size(); ++i)
    overrides += (i ? ", " : "") + JsonString(plan.overrides[i]);
  overrides += "]";
  return std::string("{\n  \"format\": \"") + kManifestFormat +
         "\",\n  \"scenario\": " + JsonString(plan.base.name) +
         ",\n  \"sweep_hash\": " + JsonString(plan.hash) +
         ",\n  \"samples\": " + std::to_string(plan.spec.samples) +
         ",\n  \"shard\": {\"index\": " + std::to_string(shard.index) +
         ", \"count\": " + std::to_string(shard.count) +
         "},\n  \"samples_in_shard\": " + std::to_string(in_shard) +
         ",\n  \"math_layer\": " + JsonString(math::kMathLayer) +
         ",\n  \"source\": " + JsonString(plan.source) + ",\n  \"overrides\": " + overrides +
         ",\n  \"scenario_text\": " + JsonString(plan.source_text) + "\n}\n";
}

fs::path DefaultSweepDirectory(const SweepPlan& plan, const Shard& shard) {
  fs::path dir = fs::path("out") / (plan.base.name + "-sweep");
  if (shard.count > 1)
    dir /= "shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
  return dir;
}

int EffectiveLanes(int lanes) { return lanes == 0 ? AutoLanes() : lanes; }

SweepOutcome RunSweep(const SweepPlan& plan, const SweepOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Shard shard = options.shard;
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec || !fs::is_directory(options.out))
    throw SweepIoError("cannot create the output folder " + options.out.string() +
                       (ec ? ": " + ec.message() : ""));

  // The journal: what earlier (interrupted) runs of this command finished.
  const fs::path journal = options.out / kJournalName;
  SweepOutcome outcome;
  std::vector<SampleResult> done;
  if (fs::exists(journal)) {
    std::uint64_t valid = 0;
    done = ReadJournal(plan, shard, journal, &valid, &outcome.journal_drop);
    if (outcome.journal_drop.rows > 0 && options.on_journal_drop)
      options.on_journal_drop(outcome.journal_drop);
    if (valid == 0) {
      fs::remove(journal, ec);
    } else if (valid < fs::file_size(journal)) {
      fs::resize_file(journal, valid, ec);  // drop a torn last line before appending
      if (ec) throw SweepIoError("cannot truncate " + journal.string() + ": " + ec.message());
    }
  }
  JournalWriter writer(journal, options.fsync);
  if (!fs::exists(journal) || fs::file_size(journal) == 0)
    writer.Append(JournalIdentity(plan, shard) + "\n" + plan.layout.Header() + "\n");
  outcome.resumed = done.size();

  std::vector<bool> have(plan.spec.samples, false);
  for (const SampleResult& r : done) have[r.index] = true;
  std::vector<std::uint64_t> pending;
  std::uint64_t in_shard = 0;
  for (std::uint64_t k = shard.index; k < plan.spec.samples; k += shard.count) {
    ++in_shard;
    if (!have[k]) pending.push_back(k);
  }

  // The pool: each worker takes the next pending sample; the journal append is serialised.
  unsigned threads = options.threads != 0 ? options.threads : std::thread::hardware_concurrency();
  threads = std::max(
      1u,
      std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(1, pending.size()))));
  const std::uint64_t limit = options.stop_after > 0
                                  ? std::min<std::uint64_t>(options.stop_after, pending.size())
                                  : pending.size();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr error;
  std::uint64_t finished_new = 0;
  std::size_t running = threads;
  std::vector<SampleResult> fresh;
  fresh.reserve(pending.size());
  const auto start = std::chrono::steady_clock::now();
  // Each worker takes the next `chunk` pending samples: one batch of lanes per controller.
  const int lanes = EffectiveLanes(options.lanes);
  const std::size_t chunk = static_cast<std::size_t>(std::max(1, lanes));
  auto worker = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(chunk);
      if (i >= limit) break;
      try {
        const std::size_t end = std::min<std::size_t>(i + chunk, limit);
        std::vector<SampleResult> rs =
            RunSamples(plan, std::span<const std::uint64_t>(pending.data() + i, end - i), lanes);
        std::string lines;
        for (const SampleResult& r : rs) lines += JournalLine(plan.layout, r);
        std::lock_guard<std::mutex> lock(mu);
        writer.Append(lines);
        for (SampleResult& r : rs) fresh.push_back(std::move(r));
        finished_new += rs.size();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        stop = true;
      }
      cv.notify_all();
    }
    std::lock_guard<std::mutex> lock(mu);
    --running;
    cv.notify_all();
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  auto report = [&](std::uint64_t n) {
    if (!options.on_progress) return;
    Progress p;
    p.done = outcome.resumed + n;
    p.total = in_shard;
    p.resumed = outcome.resumed;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    options.on_progress(p);
  };
  {
    std::unique_lock<std::mutex> lock(mu);
    std::uint64_t reported = ~std::uint64_t{0};
    while (running > 0) {
      cv.wait_for(lock, std::chrono::milliseconds(500));
      const std::uint64_t n = finished_new;
      lock.unlock();
      report(n);
      reported = n;
      if (options.cancel && !stop.load() && options.cancel()) stop = true;
      lock.lock();
    }
    // The final count, also when the workers were done before the first report (a short or a
    // wholly resumed sweep): a progress line always ends at done == total.
    if (reported != finished_new) {
      const std::uint64_t n = finished_new;
      lock.unlock();
      report(n);
    }
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  outcome.ran = finished_new;
  outcome.finished = outcome.resumed + outcome.ran == in_shard;
  outcome.results = std::move(done);
  outcome.results.insert(outcome.results.end(), std::make_move_iterator(fresh.begin()),
                         std::make_move_iterator(fresh.end()));
  std::sort(outcome.results.begin(), outcome.results.end(),
            [](const SampleResult& a, const SampleResult& b) { return a.index < b.index; });
  if (outcome.finished) {
    outcome.summary = Summarize(plan.layout, plan.spec, outcome.results, plan.base.name, plan.hash);
    WriteOutputs(plan, shard, options.out, outcome.results, outcome.summary);
  }
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return outcome;
}

namespace {

struct ManifestInfo {
  Shard shard;
  std::string hash;
  std::string source, scenario_text;
  std::vector<std::string> overrides;
};

ManifestInfo ReadManifest(const fs::path& dir) {
  const fs::path manifest = dir / kManifestName;
  if (!fs::exists(manifest))
    throw SweepUsageError(dir.string() + " has no " + kManifestName +
                          " (not the output folder of a finished `quadsmc sweep`)");
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFileText(manifest));
    if (j.at("format").get<std::string>() != kManifestFormat)
      throw SweepUsageError(manifest.string() + " has format " + j.at("format").dump() +
                            ", this quadsmc reads \"" + kManifestFormat + "\"");
    ManifestInfo m;
    m.shard = Shard{j.at("shard").at("index").get<std::uint64_t>(),
                    j.at("shard").at("count").get<std::uint64_t>()};
    if (m.shard.count < 1 || m.shard.index >= m.shard.count)
      throw SweepUsageError(manifest.string() + ": shard " + m.shard.Text() + " is not i/N");
    m.hash = j.at("sweep_hash").get<std::string>();
    m.source = j.at("source").get<std::string>();
    m.scenario_text = j.at("scenario_text").get<std::string>();
    m.overrides = j.at("overrides").get<std::vector<std::string>>();
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw SweepUsageError(manifest.string() + " is not a sweep manifest: " + e.what());
  }
}

SweepPlan PlanOfManifest(const ManifestInfo& m, const fs::path& dir) {
  SweepPlan plan = PlanSweep(m.scenario_text, m.source, m.overrides);
  if (plan.hash != m.hash)
    throw SweepUsageError((dir / kManifestName).string() + " records sweep " + m.hash +
                          " but its scenario text plans sweep " + plan.hash +
                          " with this quadsmc build");
  return plan;
}

}  // namespace

SweepPlan ReadSweepPlan(const fs::path& dir) { return PlanOfManifest(ReadManifest(dir), dir); }

namespace {

/// Why a folder given to merge holds no finished shard, with the shard its journal names.
std::string UnfinishedFolderText(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return dir.string() + " (no such folder: its shard never started)";
  const fs::path journal = dir / kJournalName;
  std::ifstream in(journal, std::ios::binary);
  std::string identity;
  if (!in || !std::getline(in, identity))
    return dir.string() + " (no " + kJournalName +
           ": not the output folder of a finished `quadsmc sweep`)";
  // "# quadsmc sweep journal 1; sweep <hash>; samples <n>; shard <i>/<N>" (JournalIdentity)
  const std::size_t s = identity.find("; samples "), h = identity.find("; shard ");
  std::uint64_t samples = 0;
  std::optional<Shard> shard;
  if (s != std::string::npos && h != std::string::npos && h > s) {
    const std::string n = identity.substr(s + 10, h - s - 10);
    std::from_chars(n.data(), n.data() + n.size(), samples);
    try {
      shard = ParseShard(identity.substr(h + 8));
    } catch (const SweepUsageError&) {
    }
  }
  if (!shard) return dir.string() + " (its " + kJournalName + " names no shard)";
  std::uint64_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  rows = rows > 0 ? rows - 1 : 0;  // the header line
  const std::uint64_t in_shard =
      shard->index < samples ? (samples - shard->index + shard->count - 1) / shard->count : 0;
  return dir.string() + " (shard " + shard->Text() + " unfinished: its journal holds " +
         std::to_string(std::min(rows, in_shard)) + " of its " + std::to_string(in_shard) +
         " samples)";
}

}  // namespace

void CheckShardFoldersFinished(const std::vector<fs::path>& dirs) {
  std::vector<std::string> unfinished;
  std::error_code ec;
  for (const fs::path& dir : dirs)
    if (!fs::exists(dir / kManifestName, ec)) unfinished.push_back(UnfinishedFolderText(dir));
  if (unfinished.empty()) return;
  std::string list;
  for (const std::string& u : unfinished) list += "\n  " + u;
  throw SweepUsageError("merge: " + std::to_string(unfinished.size()) + " of the " +
                        std::to_string(dirs.size()) + " folders " +
                        (unfinished.size() == 1 ? "has" : "have") + " no " + kManifestName +
                        " (not a finished shard):" + list +
                        "\nrun those shards again (each resumes from its journal), then merge");
}

SweepOutcome MergeSweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  const auto t0 = std::chrono::steady_clock::now();
  if (dirs.empty()) throw SweepUsageError("merge: no shard folders given");
  CheckShardFoldersFinished(dirs);
  struct ShardDir {
    fs::path dir;
    Shard shard;
  };
  std::vector<ShardDir> shards;
  std::optional<SweepPlan> plan;
  for (const fs::path& dir : dirs) {
    const ManifestInfo m = ReadManifest(dir);
    if (!plan) plan = PlanOfManifest(m, dir);
    if (m.hash != plan->hash)
      throw SweepUsageError("merge: " + dir.string() + " is sweep " + m.hash + ", " +
                            shards.front().dir.string() + " is sweep " + plan->hash +
                            ": folders of different sweeps");
    shards.push_back({dir, m.shard});
  }
  std::vector<SampleResult> all;
  std::vector<int> owner(plan->spec.samples, -1);
  for (std::size_t d = 0; d < shards.size(); ++d) {
    const fs::path csv = shards[d].dir / "samples.csv";
    std::vector<SampleResult> rows;
    try {
      rows = ParseSamplesCsv(plan->layout, ReadFileText(csv));
    } catch (const std::invalid_argument& e) {
      throw SweepUsageError("merge: " + csv.string() + ": " + e.what());
    }
    for (SampleResult& r : rows) {
      CheckReadBack(*plan, r, csv.string());
      if (!shards[d].shard.Contains(r.index))
        throw SweepUsageError("merge: " + csv.string() + ": sample " + std::to_string(r.index) +
                              " is not in shard " + shards[d].shard.Text());
      if (owner[r.index] >= 0)
        throw SweepUsageError("merge: sample " + std::to_string(r.index) + " is in both " +
                              shards[static_cast<std::size_t>(owner[r.index])].dir.string() +
                              " and " + shards[d].dir.string());
      owner[r.index] = static_cast<int>(d);
      all.push_back(std::move(r));
    }
  }
  std::uint64_t missing = 0, first_missing = 0;
  for (std::uint64_t k = plan->spec.samples; k-- > 0;)
    if (owner[k] < 0) {
      ++missing;
      first_missing = k;
    }
  if (missing > 0) {
    // Shards of one split: name the slices that no folder holds.
    std::string absent;
    const std::uint64_t count = shards.front().shard.count;
    if (std::all_of(shards.begin(), shards.end(),
                    [&](const ShardDir& s) { return s.shard.count == count; })) {
      std::vector<bool> given(count, false);
      for (const ShardDir& s : shards) given[s.shard.index] = true;
      for (std::uint64_t i = 0; i < count; ++i)
        if (!given[i]) absent += (absent.empty() ? "" : ", ") + Shard{i, count}.Text();
      absent = "; no folder holds shard " + absent;
    }
    throw SweepUsageError(
        "merge: " + std::to_string(missing) + " of " + std::to_string(plan->spec.samples) +
        " samples are in none of the folders (the first: sample " + std::to_string(first_missing) +
        ")" + absent + "; merge every shard of the sweep");
  }
  std::sort(all.begin(), all.end(),
            [](const SampleResult& a, const SampleResult& b) { return a.index < b.index; });
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw SweepIoError("cannot create the output folder " + out.string());
  SweepOutcome outcome;
  outcome.summary = Summarize(plan->layout, plan->spec, all, plan->base.name, plan->hash);
  WriteOutputs(*plan, Shard{}, out, all, outcome.summary);
  outcome.results = std::move(all);
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return outcome;
}

}  // namespace quadsmc::sweep
