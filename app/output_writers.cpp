#include "output_writers.hpp"

#include <unistd.h>

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <ostream>

#include "build_info.hpp"
#include "metrics_json.hpp"
#include "quadsmc/metrics/metric_names.hpp"
#include "quadsmc/scenario/names.hpp"

namespace quadsmc::cli {

namespace {

using nlohmann::json;

json TomlToJson(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    json o = json::object();
    for (const auto& [k, v] : *t) o[std::string(k.str())] = TomlToJson(v);
    return o;
  }
  if (const auto* a = n.as_array()) {
    json arr = json::array();
    for (const toml::node& e : *a) arr.push_back(TomlToJson(e));
    return arr;
  }
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* f = n.as_floating_point()) return NumberOrNull(f->get());
  if (const auto* b = n.as_boolean()) return b->get();
  return nullptr;
}

}  // namespace

std::string ShortestDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

bool WriteLogCsv(std::FILE* f, const RunResult& result) {
  // Formatted through one reused buffer straight to the file: a whole 60 s log as one string
  // would be ~10 MB of fresh memory per controller (page faults and regrowth dominated the run).
  constexpr std::size_t kBufferSize = 1 << 20;
  const LogLayout& layout = *result.layout;
  const std::size_t columns = static_cast<std::size_t>(layout.size());
  const std::size_t max_row = columns * 26 + 2;  // 24 chars a double, comma, newline
  std::vector<char> buffer(kBufferSize);
  std::size_t used = 0;
  bool ok = true;
  auto flush = [&] {
    ok = ok && std::fwrite(buffer.data(), 1, used, f) == used;
    used = 0;
  };
  const std::vector<std::string>& names = layout.names();
  std::string header;
  for (std::size_t i = 0; i < names.size(); ++i) header += (i ? "," : "") + names[i];
  header += '\n';
  ok = std::fwrite(header.data(), 1, header.size(), f) == header.size();
  std::vector<double> row(columns);
  for (const LogRow& r : result.log) {
    if (kBufferSize - used < max_row) flush();
    layout.Flatten(r, row.data());
    char* p = buffer.data() + used;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) *p++ = ',';
      if (std::isfinite(row[i])) {
        p = std::to_chars(p, p + 24, row[i]).ptr;
      } else {
        const std::string text = ShortestDouble(row[i]);
        p = std::copy(text.begin(), text.end(), p);
      }
    }
    *p++ = '\n';
    used = static_cast<std::size_t>(p - buffer.data());
  }
  flush();
  return ok;
}

std::string MetricsCsv(const std::vector<RunRecord>& runs, const scenario::Scenario& s) {
  (void)s;
  std::string out = "controller,law,status,window,complete,channel,metric,value\n";
  for (const RunRecord& run : runs) {
    const RunResult& r = run.result;
    const std::string prefix =
        r.controller + "," + run.law + "," + std::string(scenario::EnumName(r.status)) + ",";
    auto row = [&](std::string_view window, std::string_view comp, std::string_view channel,
                   std::string_view metric, std::string_view value) {
      out += prefix;
      for (const std::string_view cell : {window, comp, channel, metric}) (out += cell) += ',';
      (out += value) += '\n';
    };
    for (const WindowMetrics& w : r.metrics.windows) {
      const std::string complete = WindowComplete(run, w) ? "true" : "false";
      for (std::size_t a = 0; a < kNumAxes; ++a)
        for (const AxisMetricName& n : kAxisMetricNames)
          row(w.window.name, complete, kAxisNames[a], n.name, ShortestDouble(w.axes[a].*n.member));
      for (std::size_t u = 0; u < kInputNames.size(); ++u)
        for (const InputMetricName& n : kInputMetricNames)
          row(w.window.name, complete, kInputNames[u], n.name,
              ShortestDouble(w.inputs[u].*n.member));
    }
    const StepMetrics& st = r.metrics.z_step;
    if (st.applicable) {
      const std::string comp = r.completed() ? "true" : "false";
      row(kStepMetricsName, comp, kStepChannel, kStepSettled, st.settled ? "1" : "0");
      row(kStepMetricsName, comp, kStepChannel, kStepSettlingTime,
          st.settled ? ShortestDouble(st.settling_time) : "");
      row(kStepMetricsName, comp, kStepChannel, kStepOvershoot,
          ShortestDouble(st.overshoot_percent));
    }
    const std::string comp = r.completed() ? "true" : "false";
    for (std::size_t i = 0; i < r.metrics.rotor_saturation.size(); ++i)
      row(kRotorSaturationName, comp, "w" + std::to_string(i + 1), kSaturatedFraction,
          ShortestDouble(r.metrics.rotor_saturation[i]));
  }
  return out;
}

json ScenarioJson(const scenario::Scenario& s) { return TomlToJson(scenario::ScenarioToTable(s)); }

std::string UtcNowIso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

json ManifestJson(const scenario::Scenario& s, const std::vector<RunRecord>& runs,
                  const ManifestContext& context) {
  json m;
  m["quadsmc_version"] = build::kVersion;
  m["git_commit"] = build::kGitCommit;
  m["git_dirty"] = build::kGitDirty;  // tracked files differed from git_commit at build time
  m["compiler"] = {{"id", build::kCompilerId},
                   {"version", build::kCompilerVersion},
                   {"flags", build::kCxxFlags},
                   {"build_type", build::kBuildType}};
  m["libraries"] = {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"tomlplusplus", std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." +
                           std::to_string(TOML_LIB_PATCH)},
      {"cli11", CLI11_VERSION},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)}};
  const std::string toml_text = scenario::ScenarioToToml(s);
  m["scenario_name"] = s.name;
  m["scenario_source"] = s.source;
  m["scenario_hash"] = scenario::Fnv1a64Hex(toml_text);
  m["scenario_hash_algorithm"] = "fnv1a-64 of scenario_toml";
  m["scenario_toml"] = toml_text;
  m["scenario"] = ScenarioJson(s);
  m["overrides"] = context.overrides;
  m["command_line"] = context.command_line;
  m["start_time_utc"] = context.start_time_utc;
  m["runs"] = json::array();
  for (const RunRecord& run : runs)
    m["runs"].push_back({{"controller", run.result.controller},
                         {"status", std::string(scenario::EnumName(run.result.status))},
                         {"steps", run.result.steps},
                         {"wall_time_s", run.wall_time_s}});
  json options = json::object();
  for (const scenario::OptionEntry& o : scenario::SpecOptions(s))
    std::visit([&](const auto& v) { options[o.key] = v; }, o.value);
  options["metrics.hf_cutoff_hz"] = s.simulation.metrics.hf_cutoff_hz;
  options["metrics.settling_band"] = s.simulation.metrics.settling_band;
  m["options"] = options;
  m["files"] = context.files;
  return m;
}

std::optional<std::string> OutputFolderProblem(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::absolute(dir, ec);
  if (ec) return "cannot resolve the output folder '" + dir.string() + "': " + ec.message();
  auto not_writable = [](const std::filesystem::path& folder) -> std::optional<std::string> {
    if (::access(folder.c_str(), W_OK | X_OK) == 0) return std::nullopt;
    return std::string(std::strerror(errno));
  };
  if (std::filesystem::exists(p, ec)) {
    if (!std::filesystem::is_directory(p, ec))
      return "output folder '" + dir.string() + "' exists and is not a folder";
    if (auto reason = not_writable(p))
      return "output folder '" + dir.string() + "' is not writable: " + *reason;
    return std::nullopt;
  }
  for (std::filesystem::path a = p.parent_path(); !a.empty(); a = a.parent_path()) {
    if (std::filesystem::exists(a, ec)) {
      if (!std::filesystem::is_directory(a, ec))
        return "cannot create output folder '" + dir.string() + "': '" + a.string() +
               "' is not a folder";
      if (auto reason = not_writable(a))
        return "cannot create output folder '" + dir.string() + "': '" + a.string() +
               "' is not writable: " + *reason;
      return std::nullopt;
    }
    if (a == a.parent_path()) break;
  }
  return "cannot create output folder '" + dir.string() + "'";
}

FolderKind FolderKindOf(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir / "sweep.json", ec) ||
      std::filesystem::exists(dir / "journal.csv", ec))
    return FolderKind::kSweep;
  if (std::filesystem::exists(dir / "manifest.json", ec)) return FolderKind::kRun;
  return FolderKind::kOther;
}

std::string ForeignFolderProblem(const std::filesystem::path& dir, FolderKind writer) {
  const FolderKind kind = FolderKindOf(dir);
  if (kind == FolderKind::kOther || kind == writer) return "";
  const bool sweep = kind == FolderKind::kSweep;
  std::error_code ec;
  const char* evidence = !sweep                                            ? "manifest.json"
                         : std::filesystem::exists(dir / "sweep.json", ec) ? "sweep.json"
                                                                           : "journal.csv";
  return "'" + dir.string() + "' is the output folder of a quadsmc " + (sweep ? "sweep" : "run") +
         " (it holds " + evidence + "); a " + (sweep ? "run" : "sweep") +
         " writes into a folder of its own: choose another --out";
}

void PrintError(std::ostream& err, bool json_mode, std::ostream& out, const std::string& message,
                int code) {
  err << "quadsmc: " << message << "\n";
  if (json_mode) out << json{{"error", message}, {"exit_code", code}}.dump(2) << "\n";
}

}  // namespace quadsmc::cli
