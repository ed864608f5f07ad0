#include "run_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "plot_step.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/scenario/names.hpp"

namespace quadsmc::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string Num(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// A progress line on stderr, only when it is a terminal and a run takes more than a second.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO) == 1) {
    if (enabled_) thread_ = std::thread([this] { Loop(); });
  }
  ~Progress() {
    if (!enabled_) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void Start(std::string label) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    label_ = std::move(label);
    started_ = Clock::now();
  }
  void Done() {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
    label_.clear();
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, std::chrono::milliseconds(250));
      if (stop_ || label_.empty()) continue;
      const double s = std::chrono::duration<double>(Clock::now() - started_).count();
      if (s < 1.0) continue;
      std::fprintf(stderr, "\r\033[K%s ... %.1f s", label_.c_str(), s);
      std::fflush(stderr);
      shown_ = true;
    }
    if (shown_) std::fputs("\r\033[K", stderr);
  }

  bool enabled_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false, shown_ = false;
  std::string label_;
  Clock::time_point started_;
};

namespace fs = std::filesystem;

/// What the plotting step writes into a run folder (tools/plot/quadsmc_plot.py).
constexpr std::array<const char*, 2> kPlotFiles = {"report.md", "report.html"};
constexpr const char* kPlotFolder = "figures";

/// The files of the previous run in `dir`, as its manifest.json lists them (plain names only:
/// a manifest edited by hand cannot name a file outside the folder). Empty without a manifest.
std::vector<std::string> PreviousRunFiles(const fs::path& dir) {
  std::vector<std::string> names;
  std::ifstream in(dir / "manifest.json", std::ios::binary);
  if (!in) return names;
  const json m = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!m.is_object() || !m.contains("files") || !m["files"].is_array()) return names;
  for (const json& f : m["files"]) {
    if (!f.is_string()) continue;
    const std::string name = f.get<std::string>();
    if (name.empty() || name.front() == '.' || name.find('/') != std::string::npos) continue;
    names.push_back(name);
  }
  return names;
}

/// Moves the finished outputs from `stage` into `dir`, replacing the previous run's: its
/// manifest goes first (a folder without one holds no finished run), then every file it listed
/// and its figures and report, then the new files come in by rename, the manifest last.
void ReplaceRunOutputs(const fs::path& dir, const fs::path& stage,
                       const std::vector<std::string>& files) {
  const bool had_run = fs::exists(dir / "manifest.json");
  std::vector<std::string> stale = PreviousRunFiles(dir);
  std::error_code ec;
  fs::remove(dir / "manifest.json", ec);
  if (had_run) {
    for (const char* f : kPlotFiles) stale.emplace_back(f);
    fs::remove_all(dir / kPlotFolder, ec);
  }
  for (const std::string& name : stale) {
    if (std::find(files.begin(), files.end(), name) != files.end()) continue;  // replaced below
    if (fs::is_directory(fs::symlink_status(dir / name, ec))) continue;
    fs::remove(dir / name, ec);
  }
  for (const std::string& name : files) {
    fs::rename(stage / name, dir / name, ec);
    if (ec)
      throw IoError("cannot move " + (stage / name).string() + " to " + (dir / name).string() +
                    ": " + ec.message());
  }
}

}  // namespace

std::string ComparisonTable(const scenario::Scenario& s, const std::vector<RunRecord>& runs) {
  struct Row {
    std::string label;
    std::vector<std::optional<double>> values;  // nullopt: not available (diverged, n/a)
    bool mark_best = true;
  };
  std::vector<Row> rows;
  const std::size_t n = runs.size();
  if (n == 0) return "";
  const char* units[kNumAxes] = {"m", "m", "m", "rad", "rad", "rad"};
  const std::vector<WindowMetrics>& windows0 = runs[0].result.metrics.windows;
  for (std::size_t w = 0; w < windows0.size(); ++w) {
    for (std::size_t a = 0; a < kNumAxes; ++a) {
      Row r{windows0[w].window.name + "  RMSE " + kAxisNames[a] + " [" + units[a] + "]", {}};
      for (const RunRecord& run : runs) {
        const auto& ws = run.result.metrics.windows;
        if (!run.result.completed() || w >= ws.size())
          r.values.emplace_back();
        else
          r.values.emplace_back(ws[w].axes[a].rmse);
      }
      rows.push_back(r);
    }
  }
  if (!windows0.empty()) {
    for (std::size_t u = 1; u < 4; ++u) {  // chattering of the attitude inputs (u1 is thrust)
      Row r{windows0[0].window.name + "  HF power share u" + std::to_string(u + 1), {}};
      for (const RunRecord& run : runs) {
        const auto& ws = run.result.metrics.windows;
        if (!run.result.completed() || ws.empty())
          r.values.emplace_back();
        else
          r.values.emplace_back(ws[0].inputs[u].hf_power_share);
      }
      rows.push_back(r);
    }
  }
  if (!runs[0].result.metrics.rotor_saturation.empty()) {
    Row r{"rotors  saturated (largest fraction)", {}};
    for (const RunRecord& run : runs) {
      const std::vector<double>& sat = run.result.metrics.rotor_saturation;
      r.values.emplace_back(sat.empty() ? 0.0 : *std::max_element(sat.begin(), sat.end()));
    }
    rows.push_back(r);
  }
  if (runs[0].result.metrics.z_step.applicable) {
    Row settle{"z step  settling time [s]", {}}, over{"z step  overshoot [%]", {}};
    for (const RunRecord& run : runs) {
      const StepMetrics& st = run.result.metrics.z_step;
      const bool ok = run.result.completed() && st.applicable;
      settle.values.push_back(ok && st.settled ? std::optional<double>(st.settling_time)
                                               : std::nullopt);
      over.values.push_back(ok ? std::optional<double>(st.overshoot_percent) : std::nullopt);
    }
    rows.push_back(settle);
    rows.push_back(over);
  }

  // Cells as text, best (lowest finite) value per row marked.
  std::vector<std::vector<std::string>> cells(rows.size(), std::vector<std::string>(n));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::optional<std::size_t> best;
    std::size_t finite = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const auto& v = rows[i].values[j];
      if (!v || !std::isfinite(*v)) continue;
      ++finite;
      if (!best || *v < *rows[i].values[*best]) best = j;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const auto& v = rows[i].values[j];
      std::string c;
      if (!v) {
        c = runs[j].result.completed() ? "n/a" : "-";
      } else {
        c = Num(*v);
      }
      if (best && *best == j && finite >= 2 && rows[i].mark_best)
        c += " *";
      else
        c += "  ";
      cells[i][j] = c;
    }
  }
  std::vector<std::string> status(n);
  for (std::size_t j = 0; j < n; ++j)
    status[j] = runs[j].result.completed() ? "completed  " : "DIVERGED  ";

  std::size_t label_w = std::string("controller").size();
  for (const Row& r : rows) label_w = std::max(label_w, r.label.size());
  std::vector<std::size_t> col_w(n);
  for (std::size_t j = 0; j < n; ++j) {
    col_w[j] = std::max(runs[j].result.controller.size() + 2, status[j].size());
    for (std::size_t i = 0; i < rows.size(); ++i) col_w[j] = std::max(col_w[j], cells[i][j].size());
  }
  auto pad_left = [](const std::string& t, std::size_t w) {
    return t.size() >= w ? t : std::string(w - t.size(), ' ') + t;
  };
  auto pad_right = [](const std::string& t, std::size_t w) {
    return t.size() >= w ? t : t + std::string(w - t.size(), ' ');
  };
  std::string out;
  const SimulationConfig& sim = s.simulation;
  out += "Scenario " + s.name + ": " + Num(sim.duration) + " s, " +
         std::string(scenario::EnumName(sim.integrator)) + " h = " + FormatDouble(sim.step) +
         " s, " + std::string(scenario::EnumName(sim.timing)) + " controller, reference " +
         ReferenceKindName(sim.reference) + "\n\n";
  auto line = [&](const std::string& label, const std::vector<std::string>& cols) {
    std::string l = pad_right(label, label_w);
    for (std::size_t j = 0; j < n; ++j) l += "  " + pad_left(cols[j], col_w[j]);
    while (!l.empty() && l.back() == ' ') l.pop_back();
    out += l + "\n";
  };
  std::vector<std::string> names(n);
  for (std::size_t j = 0; j < n; ++j) names[j] = runs[j].result.controller + "  ";
  line("controller", names);
  std::vector<std::string> laws(n);
  for (std::size_t j = 0; j < n; ++j) laws[j] = runs[j].law + "  ";
  line("law", laws);
  line("status", status);
  std::size_t total_w = label_w;
  for (std::size_t j = 0; j < n; ++j) total_w += 2 + col_w[j];
  out += std::string(total_w, '-') + "\n";
  std::string last_group;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string group = rows[i].label.substr(0, rows[i].label.find("  "));
    if (!last_group.empty() && group != last_group) out += "\n";
    last_group = group;
    line(rows[i].label, cells[i]);
  }
  out +=
      "\n* best (lowest) value of the row among completed runs; - : run diverged (no valid "
      "metrics)\n";
  for (const RunRecord& run : runs)
    if (!run.result.completed()) out += run.result.controller + ": " + run.result.Describe() + "\n";
  return out;
}

int CheckCommand(const std::string& file, const std::vector<std::string>& overrides, bool json_mode,
                 std::ostream& out, std::ostream& err) {
  try {
    const scenario::Scenario s = scenario::LoadScenario(file, overrides);
    if (json_mode)
      out << ScenarioJson(s).dump(2) << "\n";
    else
      out << scenario::ScenarioToToml(s);
    return kExitOk;
  } catch (const scenario::ScenarioError& e) {
    PrintError(err, json_mode, out, e.what(), kExitUsage);
    return kExitUsage;
  }
}

int RunCommand(const RunOptions& options, std::ostream& out, std::ostream& err) {
  const std::string start_time = UtcNowIso8601();
  scenario::Scenario s;
  try {
    s = scenario::LoadScenario(options.file, options.overrides);
  } catch (const scenario::ScenarioError& e) {
    PrintError(err, options.json, out, e.what(), kExitUsage);
    return kExitUsage;
  }
  if (!options.controllers.empty()) {
    std::vector<AnyControllerConfig> kept;
    std::vector<std::string> kept_presets;
    std::set<std::string> seen;
    for (const std::string& want : options.controllers) {
      auto it =
          std::find_if(s.controllers.begin(), s.controllers.end(),
                       [&](const AnyControllerConfig& c) { return ControllerName(c) == want; });
      if (it == s.controllers.end()) {
        std::string names;
        for (const AnyControllerConfig& c : s.controllers)
          names += (names.empty() ? "" : ", ") + ControllerName(c);
        PrintError(err, options.json, out,
                   "--controllers: no controller named '" + want + "' in " + options.file +
                       " (controllers: " + names + ")",
                   kExitUsage);
        return kExitUsage;
      }
      if (!seen.insert(want).second) continue;
      kept.push_back(*it);
      kept_presets.push_back(
          s.controller_presets[static_cast<std::size_t>(it - s.controllers.begin())]);
    }
    s.controllers = kept;
    s.controller_presets = kept_presets;
  }
  const std::filesystem::path dir =
      options.out_dir.empty() ? s.OutputDirectory() : std::filesystem::path(options.out_dir);
  if (auto problem = OutputFolderProblem(dir)) {
    PrintError(err, options.json, out, *problem, kExitUsage);
    return kExitUsage;
  }
  if (const std::string foreign = ForeignFolderProblem(dir, FolderKind::kRun); !foreign.empty()) {
    PrintError(err, options.json, out, foreign, kExitUsage);
    return kExitUsage;
  }
  if (fs::is_directory(dir))
    for (const std::string& name : scenario::RemoveStaleTemporaries(dir))
      if (!options.quiet)
        err << "quadsmc: removed " << (dir / name).string()
            << ", a temporary of an interrupted run\n";

  // The flights, one after another in scenario order (deterministic by construction).
  std::vector<RunRecord> runs;
  {
    Progress progress(!options.quiet);
    for (std::size_t i = 0; i < s.controllers.size(); ++i) {
      const AnyControllerConfig& c = s.controllers[i];
      const std::string& name = ControllerName(c);
      progress.Start("quadsmc: running " + name + " (" + std::to_string(i + 1) + "/" +
                     std::to_string(s.controllers.size()) + ")");
      const auto t0 = Clock::now();
      RunRecord rec;
      try {
        rec.result = Simulate(s.simulation, c);
      } catch (const ValidationError& e) {
        progress.Done();
        PrintError(err, options.json, out, std::string(s.source) + ": error: " + e.what(),
                   kExitUsage);
        return kExitUsage;
      }
      rec.result.controller = name;
      rec.law = LawLabel(c);
      rec.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
      progress.Done();
      runs.push_back(std::move(rec));
    }
  }

  // The outputs: each file complete under a temporary name in a staging folder inside `dir`,
  // then moved into place in place of the previous run's (ReplaceRunOutputs).
  ManifestContext ctx;
  ctx.start_time_utc = start_time;
  ctx.command_line = options.command_line;
  ctx.overrides = options.overrides;
  const fs::path stage = dir / scenario::TemporaryName("run");
  try {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw IoError("cannot create output folder " + dir.string() + ": " + ec.message());
    scenario::TemporaryPath stage_registered(stage, /*folder=*/true);
    fs::create_directory(stage, ec);
    if (ec) throw IoError("cannot create " + stage.string() + ": " + ec.message());
    std::vector<scenario::TemporaryPath> staged;
    auto write = [&](const std::string& name, const auto& content) {
      staged.emplace_back(stage / name);
      WriteFileAtomically(stage, name, content);
      ctx.files.push_back(name);
    };
    if (s.output.csv) {
      for (const RunRecord& run : runs)
        write(run.result.controller + ".csv",
              [&run](std::FILE* f) { return WriteLogCsv(f, run.result); });
    }
    write("metrics.json", MetricsJson(s, runs).dump(2) + "\n");
    write("metrics.csv", MetricsCsv(runs, s));
    ctx.files.push_back("manifest.json");
    staged.emplace_back(stage / "manifest.json");
    WriteFileAtomically(stage, "manifest.json", ManifestJson(s, runs, ctx).dump(2) + "\n");
    ReplaceRunOutputs(dir, stage, ctx.files);
    fs::remove(stage, ec);
  } catch (const std::bad_alloc&) {
    std::error_code ec;
    fs::remove_all(stage, ec);
    throw;  // main's handler reports it
  } catch (const IoError& e) {
    std::error_code ec;
    fs::remove_all(stage, ec);
    PrintError(err, options.json, out, e.what(), kExitFailure);
    return kExitFailure;
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(stage, ec);
    PrintError(err, options.json, out, std::string("cannot write the outputs: ") + e.what(),
               kExitFailure);
    return kExitFailure;
  }

  const bool any_diverged = std::any_of(runs.begin(), runs.end(),
                                        [](const RunRecord& r) { return !r.result.completed(); });
  const int code = any_diverged ? kExitDiverged : kExitOk;

  if (!options.quiet && !options.json) {
    out << ComparisonTable(s, runs) << "\noutputs written to " << dir.string() << "/\n";
    out.flush();
  }
  const std::string plot_state =
      PlotOutputFolder(dir, !options.no_plot && s.output.plot, options.python, options.quiet,
                       options.json, err, s.output.formats);
  if (options.json) {
    json j;
    j["scenario"] = s.name;
    j["output_directory"] = dir.string();
    j["exit_code"] = code;
    j["figures"] = plot_state;
    j["files"] = ctx.files;
    j["runs"] = json::array();
    for (const RunRecord& run : runs)
      j["runs"].push_back({{"controller", run.result.controller},
                           {"law", run.law},
                           {"status", std::string(scenario::EnumName(run.result.status))},
                           {"end_time", run.result.end_time},
                           {"message", run.result.Describe()},
                           {"wall_time_s", run.wall_time_s}});
    out << j.dump(2) << "\n";
  }
  return code;
}

}  // namespace quadsmc::cli
