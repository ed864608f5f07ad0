#pragma once
/// @file Monte Carlo sweeps: plan, per-sample runs, the thread pool, the crash-safe journal,
/// shards and their merge (docs/sweeps.md).
///
/// Determinism: sample k is a pure function of the scenario file and k (spec.hpp), results are
/// combined in sample order, and every number is written in shortest round-trip form, so the
/// outputs are the same bytes whatever the thread count, the shard split, or how often the
/// sweep was interrupted and resumed.

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "quadsmc/scenario/atomic_file.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/sweep/results.hpp"
#include "quadsmc/sweep/spec.hpp"
#include "quadsmc/sweep/statistics.hpp"

namespace quadsmc::sweep {

/// Bad usage that is not a scenario error: a malformed --shard, a journal or shard folder that
/// belongs to another sweep, shards that do not cover the sweep. Exit code 2.
class SweepUsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file could not be read or written. Exit code 1. The error of the shared atomic writer
/// (quadsmc/scenario/atomic_file.hpp), so every output failure is one type.
using SweepIoError = scenario::IoError;

/// Everything a sweep needs, derived once from the scenario file's text.
struct SweepPlan {
  std::string source;       ///< the file name, for messages
  std::string source_text;  ///< the file's text (kept in sweep.json so `merge` can re-plan)
  std::vector<std::string> overrides;  ///< `--set key.path=value`, applied before planning
  scenario::Scenario base;             ///< the scenario without its [sweep] table
  /// `base` with every default filled in (scenario::ScenarioToToml) and an explicit [plant]:
  /// the table each sample's overrides are applied to.
  toml::table effective;
  SweepSpec spec;
  TableLayout layout;
  std::string hash;  ///< FNV-1a 64 of the effective scenario and the canonical sweep spec
};

/// The table every sample (or tuning candidate) starts from: the effective scenario's text
/// (scenario::ScenarioToToml: every default explicit) parsed, with an explicit [plant], so key
/// paths such as plant.mass or plant.drag[3] exist and have their nominal value.
toml::table EffectiveTable(const std::string& effective_text, const std::string& source);

/// Parses the text, applies the overrides ("key.path=value", the `--set` syntax; sweep keys such
/// as sweep.samples included), splits off [sweep], validates the scenario and the sweep spec.
/// Throws scenario::ScenarioError (exit 2) for any problem, naming the key path.
SweepPlan PlanSweep(std::string_view text, std::string_view source,
                    const std::vector<std::string>& overrides = {});
/// A scenario file's text; scenario::ScenarioError (exit 2) when it cannot be read.
std::string ReadScenarioText(const std::filesystem::path& path);
/// Reads the file (scenario::ScenarioError when unreadable), then PlanSweep.
SweepPlan PlanSweepFile(const std::filesystem::path& path,
                        const std::vector<std::string>& overrides = {});

/// Flies sample `index`: draws its values, applies them to the effective scenario, validates
/// (a drawn value outside its key's domain throws scenario::ScenarioError naming the sample),
/// and runs every controller without a log (metrics computed online).
SampleResult RunSample(const SweepPlan& plan, std::uint64_t index);

/// The given samples, each controller's flights that share their structure flown `lanes` at a
/// time in SIMD lanes (FlyInLanes; the others alone): the same results as RunSample on each.
std::vector<SampleResult> RunSamples(const SweepPlan& plan, std::span<const std::uint64_t> indices,
                                     int lanes);

/// SweepOptions::lanes resolved: 0 becomes AutoLanes().
int EffectiveLanes(int lanes);

/// The i-th of N disjoint slices: the samples k with k % N == i.
struct Shard {
  std::uint64_t index = 0, count = 1;
  bool Contains(std::uint64_t k) const { return k % count == index; }
  std::string Text() const;  ///< "i/N"
};
/// Parses "i/N" (0 <= i < N, 1 <= N <= kMaxSamples). Throws SweepUsageError.
Shard ParseShard(std::string_view text);

/// Progress of a running sweep (for the terminal line).
struct Progress {
  std::uint64_t done = 0, total = 0;  ///< samples of this shard finished / to finish
  std::uint64_t resumed = 0;          ///< of `done`, read back from the journal
  double elapsed_s = 0.0;             ///< wall time since the first new sample started
};

/// The rows of a journal that a resume could not read back: the first bad line and every line
/// after it (their samples are flown again).
struct JournalDrop {
  std::uint64_t rows = 0;        ///< lines dropped, the bad one included
  std::uint64_t first_line = 0;  ///< its line number in journal.csv (1 = the identity line)
  std::string reason;            ///< why it was not read back: "fails its checksum (...)"
};

struct SweepOptions {
  unsigned threads = 0;  ///< 0: std::thread::hardware_concurrency()
  /// Flights a batch of SIMD lanes holds (docs/sweeps.md, "Lanes"): 0 the widest this CPU runs
  /// (AutoLanes), 1 every flight alone, 2, 4 or 8. The outputs are the same bytes for every value.
  int lanes = 0;
  Shard shard;
  std::filesystem::path out;  ///< output folder (created)
  /// Called from the coordinating thread about twice a second and at the end.
  std::function<void(const Progress&)> on_progress;
  /// Called once, before any flight, when the journal had rows that could not be read back.
  std::function<void(const JournalDrop&)> on_journal_drop;
  /// Polled from the coordinating thread (with on_progress, and after each finished sample):
  /// once it returns true no new sample starts, the flights under way finish and are journaled
  /// (a later call resumes them) and the outputs are not written (finished = false). The Python
  /// module's Ctrl-C check (docs/python.md).
  std::function<bool()> cancel;
  /// Test hook: stop after this many new samples (0: no limit), leaving the journal as an
  /// interrupted run would. The outputs are not written.
  std::uint64_t stop_after = 0;
  /// fsync the journal after every sample (survives a power cut, not only a kill; slower).
  bool fsync = false;
};

/// What a sweep (or a merge) produced.
struct SweepOutcome {
  std::vector<SampleResult> results;  ///< this shard's samples, in sample order
  SweepSummary summary;
  std::uint64_t resumed = 0;  ///< samples read back from the journal
  std::uint64_t ran = 0;      ///< samples flown by this call
  double wall_s = 0.0;
  bool finished = true;  ///< false when stop_after or cancel stopped it early
  /// The journal's rows dropped on resume; rows == 0 when every row was read back.
  JournalDrop journal_drop;
};

/// Runs the shard's samples that the journal in `options.out` does not hold yet, on a pool of
/// threads, appending each finished sample to the journal (flushed) as it finishes; then writes
/// samples.csv, summary.json and sweep.json (each to a temporary name, then renamed).
SweepOutcome RunSweep(const SweepPlan& plan, const SweepOptions& options);

/// The plan recorded in an output folder's sweep.json (its scenario text and overrides,
/// re-planned). Throws SweepUsageError when the folder holds no sweep manifest, or one whose
/// recorded hash this build does not reproduce.
SweepPlan ReadSweepPlan(const std::filesystem::path& dir);

/// Throws SweepUsageError naming every folder of `dirs` that holds no finished shard (no
/// sweep.json): a missing folder, or the shard its journal names and how far it got.
void CheckShardFoldersFinished(const std::vector<std::filesystem::path>& dirs);

/// Combines the outputs of shard folders (each with sweep.json and samples.csv) of one sweep into
/// `out`: samples.csv, summary.json and sweep.json identical to a single-machine run's. Throws
/// SweepUsageError when the folders are of different sweeps, overlap or leave samples out.
SweepOutcome MergeSweeps(const std::vector<std::filesystem::path>& dirs,
                         const std::filesystem::path& out);

/// The journal's first line for a plan and shard: it names the sweep (hash) and the shard, so a
/// journal of another sweep is never resumed.
std::string JournalIdentity(const SweepPlan& plan, const Shard& shard);

/// sweep.json text: format, scenario name, hash, sample count, shard, the math layer the results
/// depend on, and the scenario file text. Not the threads or lanes a sweep was flown with: they
/// change no result, and a merge's manifest equals a single run's byte for byte.
std::string SweepManifestJson(const SweepPlan& plan, const Shard& shard, std::uint64_t in_shard);

/// The default output folder: out/<scenario name>-sweep (a shard: .../shard-<i>-of-<N>).
std::filesystem::path DefaultSweepDirectory(const SweepPlan& plan, const Shard& shard);

}  // namespace quadsmc::sweep
