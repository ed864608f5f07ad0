// End-to-end tests of the built `quadsmc` binary on the shipped scenarios.
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "cli_test_helpers.hpp"

namespace quadsmc::clitest {
namespace {

using nlohmann::json;

// The CSV columns as documented in docs/outputs.md (written out here, independently of
// LogLayout, so a change of the writer's columns fails this test).
const std::vector<std::string>& DocumentedColumns() {
  static const std::vector<std::string> c = {
      "t",      "x",       "y",         "z",       "phi",   "theta", "psi",   "vx",     "vy",
      "vz",     "p",       "q",         "r",       "x_ref", "y_ref", "z_ref", "vx_ref", "vy_ref",
      "vz_ref", "phi_des", "theta_des", "psi_des", "e_x",   "e_y",   "e_z",   "e_phi",  "e_theta",
      "e_psi",  "u1",      "u2",        "u3",      "u4",    "w1",    "w2",    "w3",     "w4",
      "s1",     "s2",      "s3",        "s4",      "s5",    "s6",    "int1",  "int2",   "int3",
      "int4",   "int5",    "int6",      "mu1_1",   "mu1_2", "mu1_3", "mu1_4", "mu1_5",  "mu1_6",
      "mu2_1",  "mu2_2",   "mu2_3",     "mu2_4",   "mu2_5", "mu2_6", "d_x",   "d_y",    "d_z",
      "d_phi",  "d_theta", "d_psi"};
  return c;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t Column(const std::string& name) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  }
};

Csv ParseCsv(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::size_t start = 0;
    while (start <= line.size()) {
      const std::size_t end = std::min(line.find(',', start), line.size());
      const std::string cell = line.substr(start, end - start);
      std::size_t used = 0;
      row.push_back(std::stod(cell, &used));
      EXPECT_EQ(used, cell.size()) << "unparsed CSV cell '" << cell << "'";
      start = end + 1;
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

// FNV-1a 64 written out again here (the manifest's hash must be reproducible by anyone).
std::string Fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Runs the paper scenario once for all tests of this file (its full 60 s of simulation).
class PaperRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(FreshDir("paper_run"));
    result_ = new CommandResult(
        RunCli({"run", Source("scenarios/paper.toml").string(), "--no-plot"}, *dir_));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete result_;
  }
  static fs::path Out() { return *dir_ / "out" / "paper"; }
  static fs::path* dir_;
  static CommandResult* result_;
};
fs::path* PaperRun::dir_ = nullptr;
CommandResult* PaperRun::result_ = nullptr;

TEST_F(PaperRun, WritesEveryFileAndNoTemporaryOnes) {
  ASSERT_TRUE(result_->exit_code == 0 || result_->exit_code == 3) << result_->err;
  EXPECT_EQ(ListFiles(Out()),
            (std::vector<std::string>{"asosmc.csv", "csmc.csv", "manifest.json", "metrics.csv",
                                      "metrics.json", "sosmc.csv"}));
}

TEST_F(PaperRun, ExitCodeSaysWhetherARunDiverged) {
  const json m = json::parse(ReadText(Out() / "metrics.json"));
  bool diverged = false;
  for (const json& r : m["runs"]) diverged |= r["status"] == "diverged";
  EXPECT_EQ(result_->exit_code, diverged ? 3 : 0);
  // docs/model.md §12: ASOSMC flies the paper's trajectory stably.
  EXPECT_EQ(m["runs"][2]["controller"], "asosmc");
  EXPECT_EQ(m["runs"][2]["status"], "completed");
}

TEST_F(PaperRun, TablePrintedWithEveryControllerAndBestMarks) {
  EXPECT_NE(result_->out.find("controller"), std::string::npos);
  for (const char* name : {"csmc", "sosmc", "asosmc"})
    EXPECT_NE(result_->out.find(name), std::string::npos) << name;
  EXPECT_NE(result_->out.find("RMSE roll [rad]"), std::string::npos);
  EXPECT_NE(result_->out.find(" *"), std::string::npos);
  EXPECT_NE(result_->out.find("outputs written to out/paper"), std::string::npos);
}

TEST_F(PaperRun, CsvHasTheDocumentedColumnsAndOneRowPerStep) {
  for (const char* name : {"csmc", "sosmc", "asosmc"}) {
    const Csv csv = ParseCsv(ReadText(Out() / (std::string(name) + ".csv")));
    EXPECT_EQ(csv.header, DocumentedColumns()) << name;
    ASSERT_FALSE(csv.rows.empty()) << name;
    for (const auto& row : csv.rows) ASSERT_EQ(row.size(), DocumentedColumns().size());
    // t_k = k h with h = 0.005 s (the paper's step); 12001 rows for a completed 60 s run.
    for (std::size_t k = 0; k < csv.rows.size(); ++k)
      ASSERT_NEAR(csv.rows[k][0], 0.005 * static_cast<double>(k), 1e-9) << name << " row " << k;
  }
  const Csv asosmc = ParseCsv(ReadText(Out() / "asosmc.csv"));
  EXPECT_EQ(asosmc.rows.size(), 12001u);
}

// Recomputes each tracking and effort metric from the CSV with the definitions of
// docs/outputs.md: samples t_start <= t < t_end (a window ending at the run's end includes its
// last sample); RMSE = sqrt(mean e^2); IAE = sum |e| h; ITAE = sum t |e| h; effort = sum u^2 h;
// total variation rate = sum |u_k - u_(k-1)| / (t_last - t_first).
TEST_F(PaperRun, MetricsJsonEqualsMetricsRecomputedFromCsv) {
  const json m = json::parse(ReadText(Out() / "metrics.json"));
  const double h = m["step"].get<double>(), duration = m["duration"].get<double>();
  const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const char* errors[6] = {"e_x", "e_y", "e_z", "e_phi", "e_theta", "e_psi"};
  // The same sums in the same order: only floating-point contraction differences remain.
  constexpr double kRel = 1e-12;
  auto near = [](double a, double b) {
    return std::abs(a - b) <= kRel * std::max(1.0, std::abs(b));
  };
  int checked = 0;
  for (const json& run : m["runs"]) {
    const Csv csv = ParseCsv(ReadText(Out() / (run["controller"].get<std::string>() + ".csv")));
    const std::size_t tc = csv.Column("t");
    for (const json& w : run["windows"]) {
      const double t0 = w["t_start"].get<double>(), t1 = w["t_end"].get<double>();
      const bool to_end = t1 >= duration - 1e-9;
      std::vector<const std::vector<double>*> rows;
      for (const auto& r : csv.rows)
        if (r[tc] >= t0 - 1e-9 && (to_end || r[tc] < t1 - 1e-9)) rows.push_back(&r);
      ASSERT_EQ(rows.size(), w["samples"].get<std::size_t>()) << run["controller"] << w["name"];
      for (int a = 0; a < 6; ++a) {
        const std::size_t c = csv.Column(errors[a]);
        double sq = 0, iae = 0, itae = 0, mx = 0;
        for (const auto* r : rows) {
          const double e = (*r)[c];
          sq += e * e;
          iae += std::abs(e) * h;
          itae += (*r)[tc] * std::abs(e) * h;
          mx = std::max(mx, std::abs(e));
        }
        const json& j = w["axes"][axes[a]];
        EXPECT_TRUE(near(j["rmse"].get<double>(), std::sqrt(sq / static_cast<double>(rows.size()))))
            << run["controller"] << " " << w["name"] << " " << axes[a];
        EXPECT_TRUE(near(j["iae"].get<double>(), iae)) << axes[a];
        EXPECT_TRUE(near(j["itae"].get<double>(), itae)) << axes[a];
        EXPECT_EQ(j["max_abs"].get<double>(), mx) << axes[a];
        ++checked;
      }
      for (int u = 0; u < 4; ++u) {
        const std::size_t c = csv.Column("u" + std::to_string(u + 1));
        double effort = 0, tv = 0;
        for (std::size_t k = 0; k < rows.size(); ++k) {
          effort += (*rows[k])[c] * (*rows[k])[c] * h;
          if (k > 0) tv += std::abs((*rows[k])[c] - (*rows[k - 1])[c]);
        }
        const double span = (*rows.back())[tc] - (*rows.front())[tc];
        const json& j = w["inputs"]["u" + std::to_string(u + 1)];
        EXPECT_TRUE(near(j["effort"].get<double>(), effort)) << u;
        EXPECT_TRUE(near(j["total_variation_rate"].get<double>(), tv / span)) << u;
        const double hf = j["hf_power_share"].get<double>();
        EXPECT_TRUE(hf >= 0.0 && hf <= 1.0) << hf;
      }
    }
  }
  EXPECT_GE(checked, 3 * 3 * 6);  // three controllers, three default windows, six axes
}

TEST_F(PaperRun, MetricsJsonHasTheAgreedStructure) {
  const json m = json::parse(ReadText(Out() / "metrics.json"));
  EXPECT_EQ(m["scenario"], "paper");
  EXPECT_EQ(m["duration"], 60.0);
  EXPECT_EQ(m["step"], 0.005);
  EXPECT_EQ(m["disturbance_onset"], 30.0);
  ASSERT_EQ(m["runs"].size(), 3u);
  for (const json& r : m["runs"]) {
    for (const char* k :
         {"controller", "law", "status", "end_time", "divergence", "windows", "z_step"})
      EXPECT_TRUE(r.contains(k)) << k;
    std::set<std::string> names;
    for (const json& w : r["windows"]) names.insert(w["name"].get<std::string>());
    EXPECT_EQ(names, (std::set<std::string>{"whole", "before_disturbance", "after_disturbance"}));
    if (r["status"] == "diverged") {
      EXPECT_TRUE(r["divergence"].is_object());
      EXPECT_TRUE(std::set<std::string>({"attitude_limit", "non_finite_state", "position_limit"})
                      .count(r["divergence"]["reason"].get<std::string>()));
      EXPECT_LT(r["end_time"].get<double>(), 60.0);
      // CSMC leaves the bound after the onset (48 s): the window that ended before it was
      // measured in full; those that contain the divergence are not complete.
      for (const json& w : r["windows"])
        EXPECT_EQ(w["complete"].get<bool>(), w["name"] == "before_disturbance") << w["name"];
    } else {
      EXPECT_TRUE(r["divergence"].is_null());
      EXPECT_EQ(r["end_time"], 60.0);
      for (const json& w : r["windows"]) EXPECT_TRUE(w["complete"].get<bool>());
    }
    const json& z = r["z_step"];
    EXPECT_TRUE(z["applicable"].get<bool>());
    if (!z["settled"].get<bool>()) {
      EXPECT_TRUE(z["settling_time"].is_null());
    }
  }
}

TEST_F(PaperRun, MetricsCsvRowsMatchMetricsJson) {
  const json m = json::parse(ReadText(Out() / "metrics.json"));
  std::istringstream in(ReadText(Out() / "metrics.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "controller,law,status,window,complete,channel,metric,value");
  int matched = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (f.size() == 7) f.emplace_back();  // empty value (settling time of an unsettled run)
    ASSERT_EQ(f.size(), 8u) << line;
    const json* run = nullptr;
    for (const json& r : m["runs"])
      if (r["controller"] == f[0]) run = &r;
    ASSERT_NE(run, nullptr) << line;
    EXPECT_EQ((*run)["status"], f[2]);
    if (f[3] == "z_step") continue;
    for (const json& w : (*run)["windows"]) {
      if (w["name"] != f[3]) continue;
      EXPECT_EQ(w["complete"].get<bool>() ? "true" : "false", f[4]);
      const json& group = w["axes"].contains(f[5]) ? w["axes"] : w["inputs"];
      EXPECT_EQ(std::stod(f[7]), group[f[5]][f[6]].get<double>()) << line;
      ++matched;
    }
  }
  EXPECT_EQ(matched, 3 * 3 * (6 * 4 + 4 * 3));
}

TEST_F(PaperRun, ManifestRecordsWhatReproducesTheRun) {
  const json m = json::parse(ReadText(Out() / "manifest.json"));
  for (const char* k : {"quadsmc_version", "git_commit", "compiler", "libraries", "scenario",
                        "scenario_toml", "scenario_hash", "start_time_utc", "runs", "options"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["scenario_hash"], Fnv1a64(m["scenario_toml"].get<std::string>()));
  EXPECT_TRUE(std::regex_match(m["start_time_utc"].get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  for (const char* lib : {"eigen", "tomlplusplus", "cli11", "nlohmann_json"})
    EXPECT_FALSE(m["libraries"][lib].get<std::string>().empty()) << lib;
  ASSERT_EQ(m["runs"].size(), 3u);
  for (const json& r : m["runs"]) EXPECT_GE(r["wall_time_s"].get<double>(), 0.0);
  EXPECT_EQ(m["options"]["model.gravity"], "z-up");
  EXPECT_EQ(m["options"]["simulation.integrator"], "ode3");
  EXPECT_EQ(m["options"]["controllers.asosmc.mu2_form"], "ratio");
  EXPECT_EQ(m["scenario"]["simulation"]["step"], 0.005);
  EXPECT_EQ(m["scenario"]["controllers"].size(), 3u);
}

TEST(Cli, CheckOutputRoundTripsThroughRun) {
  const fs::path d = FreshDir("roundtrip");
  const CommandResult check = RunCli({"check", Source("scenarios/paper.toml").string()}, d);
  ASSERT_EQ(check.exit_code, 0) << check.err;
  WriteText(d / "effective.toml", check.out);
  const CommandResult again = RunCli({"check", "effective.toml"}, d);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, check.out);  // a fixed point: every default was already written

  const std::vector<std::string> set = {"--set", "simulation.duration=5", "--no-plot", "-q"};
  auto args = [&](const std::string& file, const std::string& out) {
    std::vector<std::string> a = {"run", file, "--out", out};
    a.insert(a.end(), set.begin(), set.end());
    return a;
  };
  const CommandResult r1 = RunCli(args(Source("scenarios/paper.toml").string(), "a"), d);
  const CommandResult r2 = RunCli(args("effective.toml", "b"), d);
  ASSERT_EQ(r1.exit_code, r2.exit_code) << r1.err << r2.err;
  for (const char* f : {"csmc.csv", "sosmc.csv", "asosmc.csv", "metrics.json", "metrics.csv"})
    EXPECT_EQ(ReadText(d / "a" / f), ReadText(d / "b" / f)) << f;
}

TEST(Cli, SameInputsGiveBitIdenticalOutputs) {
  const fs::path d = FreshDir("determinism");
  for (const char* out : {"a", "b"}) {
    const CommandResult r = RunCli({"run", Source("scenarios/paper.toml").string(), "--out", out,
                                    "--set", "simulation.duration=10", "--no-plot", "-q"},
                                   d);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  }
  for (const char* f : {"csmc.csv", "sosmc.csv", "asosmc.csv", "metrics.json", "metrics.csv"})
    EXPECT_EQ(ReadText(d / "a" / f), ReadText(d / "b" / f)) << f;
}

TEST(Cli, SetOverridesChangeTheRun) {
  const fs::path d = FreshDir("set_overrides");
  const CommandResult r =
      RunCli({"run", Source("scenarios/paper.toml").string(), "--out", "o", "--no-plot", "-q",
              "--set", "simulation.duration=2", "--set", "controllers.asosmc.beta.z=6", "--set",
              "simulation.integrator=rk4"},
             d);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  EXPECT_EQ(ParseCsv(ReadText(d / "o" / "asosmc.csv")).rows.size(), 401u);  // 2 s / 0.005 s + 1
  const json m = json::parse(ReadText(d / "o" / "manifest.json"));
  EXPECT_EQ(m["scenario"]["simulation"]["duration"], 2.0);
  EXPECT_EQ(m["scenario"]["simulation"]["integrator"], "rk4");
  // The partial override changed beta_z only; the other axes keep the Table 2 K33 values.
  EXPECT_EQ(m["scenario"]["controllers"][2]["beta"],
            json::parse("[0.05, 0.05, 6.0, 12.0, 12.0, 12.0]"));
  EXPECT_EQ(m["overrides"].size(), 3u);
}

TEST(Cli, ControllersOptionRunsOnlyTheNamedOnes) {
  const fs::path d = FreshDir("controllers_option");
  const CommandResult r =
      RunCli({"run", Source("scenarios/paper.toml").string(), "--out", "o", "--controllers",
              "asosmc", "--set", "simulation.duration=2", "--no-plot", "-q"},
             d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ListFiles(d / "o"), (std::vector<std::string>{"asosmc.csv", "manifest.json",
                                                          "metrics.csv", "metrics.json"}));
  EXPECT_TRUE(r.out.empty()) << "--quiet printed: " << r.out;
}

TEST(Cli, DivergedRunsAreReportedAndStillWritten) {
  // docs/model.md §12: the literal "+g" makes every controller fail quickly.
  const fs::path d = FreshDir("diverged");
  const CommandResult r = RunCli({"run", Source("scenarios/paper.toml").string(), "--out", "o",
                                  "--set", "model.gravity=paper-literal", "--no-plot"},
                                 d);
  ASSERT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("DIVERGED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("diverged at t = "), std::string::npos) << r.out;
  const json m = json::parse(ReadText(d / "o" / "metrics.json"));
  for (const json& run : m["runs"]) {
    EXPECT_EQ(run["status"], "diverged");
    EXPECT_FALSE(run["divergence"]["message"].get<std::string>().empty());
    for (const json& w : run["windows"]) EXPECT_FALSE(w["complete"].get<bool>());
  }
  EXPECT_NE(ReadText(d / "o" / "metrics.csv").find(",diverged,"), std::string::npos);
}

TEST(Cli, JsonSummaryOnStdout) {
  const fs::path d = FreshDir("json_summary");
  const CommandResult r = RunCli({"run", Source("scenarios/paper.toml").string(), "--out", "o",
                                  "--set", "simulation.duration=2", "--no-plot", "--json"},
                                 d);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["exit_code"].get<int>(), r.exit_code);
  EXPECT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["output_directory"], "o");

  const CommandResult bad = RunCli({"run", "missing.toml", "--json"}, d);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(json::parse(bad.out)["exit_code"], 2);
}

TEST(Cli, FiguresSkippedWithoutInterpreterButRunSucceeds) {
  const fs::path d = FreshDir("plot_skip");
  const CommandResult r = RunCli({"run", Source("scenarios/paper.toml").string(), "--out", "o",
                                  "--controllers", "asosmc", "--set", "simulation.duration=2"},
                                 d, "QUADSMC_PYTHON=/nonexistent/python3");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("figures skipped"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("apt-get install python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("quadsmc plot o"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(d / "o" / "metrics.json"));
}

TEST(Cli, AnOutputFileThatCannotBeWrittenIsExitCodeOne) {
  const fs::path d = FreshDir("io_error");
  fs::create_directories(d / "o" / "metrics.json");  // a folder where a file must go
  const CommandResult r =
      RunCli({"run", Source("scenarios/paper.toml").string(), "--out", "o", "--controllers",
              "asosmc", "--set", "simulation.duration=1", "--no-plot", "-q"},
             d);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("metrics.json"), std::string::npos) << r.err;
  // No temporary file is left behind that could be taken for a result.
  for (const std::string& f : ListFiles(d / "o"))
    EXPECT_EQ(f.find(".tmp-"), std::string::npos) << f;
}

TEST(Cli, EveryShippedScenarioPassesCheck) {
  const fs::path d = FreshDir("shipped");
  int n = 0;
  for (const auto& e : fs::directory_iterator(Source("scenarios"))) {
    if (e.path().extension() != ".toml") continue;
    const CommandResult r = RunCli({"check", e.path().string()}, d);
    EXPECT_EQ(r.exit_code, 0) << e.path() << ": " << r.err;
    ++n;
  }
  EXPECT_GE(n, 4);
}

TEST(Cli, HelpVersionListAndEquations) {
  const fs::path d = FreshDir("help");
  const CommandResult version = RunCli({"--version"}, d);
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("quadsmc 0."), std::string::npos) << version.out;
  for (const char* cmd : {"run", "check", "list", "equations", "plot"}) {
    const CommandResult h = RunCli({cmd, "--help"}, d);
    EXPECT_EQ(h.exit_code, 0) << cmd;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << cmd << h.out;
  }
  const CommandResult list = RunCli({"list"}, d);
  EXPECT_EQ(list.exit_code, 0);
  for (const char* name : {"simulink-mambo", "asosmc-beta-k32", "figure-eight", "ode3",
                           "continuous", "paper-literal", "command-filter"})
    EXPECT_NE(list.out.find(name), std::string::npos) << name;
  const CommandResult eq = RunCli({"equations", Source("scenarios/paper.toml").string()}, d);
  EXPECT_EQ(eq.exit_code, 0) << eq.err;
  // Table 1 substituted: 1/m = 1/0.0627 and l/I_x = 0.0625/0.0569e-3 (docs/model.md §9: 1098.4).
  EXPECT_NE(eq.out.find("15.9489633"), std::string::npos) << eq.out;
  EXPECT_NE(eq.out.find("1098.4"), std::string::npos);
  EXPECT_NE(eq.out.find("- 9.8"), std::string::npos);  // z up: -g
  const CommandResult usage = RunCli({"run"}, d);
  EXPECT_EQ(usage.exit_code, 2);
  const CommandResult unknown = RunCli({"fly"}, d);
  EXPECT_EQ(unknown.exit_code, 2);
}

// docs/baselines.md: the seven controllers of scenarios/baselines.toml fly the paper's flight;
// every one whose preset is stated to suit the paper's vehicle completes it (CSMC with its
// Table 2 gains is the paper's own and is stated not to, docs/model.md §12). Each logs its own
// signals under its own column names.
TEST(Cli, BaselinesScenarioCompletesForEveryPresetStatedToSuitThePaperVehicle) {
  const fs::path d = FreshDir("baselines");
  const CommandResult r =
      RunCli({"run", Source("scenarios/baselines.toml").string(), "--out", "o", "--no-plot"}, d);
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  const json m = json::parse(ReadText(d / "o" / "metrics.json"));
  std::map<std::string, std::string> status, law;
  for (const json& run : m["runs"]) {
    status[run["controller"]] = run["status"];
    law[run["controller"]] = run["law"];
  }
  ASSERT_EQ(status.size(), 7u);
  for (const char* c : {"sosmc", "asosmc", "csmc-bl", "ntsmc", "pid", "se3"})
    EXPECT_EQ(status[c], "completed") << c;
  EXPECT_EQ(law["pid"], "pid");
  EXPECT_EQ(law["csmc-bl"], "csmc-bl");
  const auto header = [&](const std::string& c) {
    const std::string text = ReadText(d / "o" / (c + ".csv"));
    return text.substr(0, text.find('\n'));
  };
  EXPECT_NE(header("pid").find(",vint_x,"), std::string::npos) << header("pid");
  EXPECT_NE(header("se3").find(",eR_x,"), std::string::npos) << header("se3");
  EXPECT_EQ(header("se3").find(",s1,"), std::string::npos) << header("se3");
  EXPECT_NE(header("ntsmc").find(",s1,"), std::string::npos) << header("ntsmc");
}

}  // namespace
}  // namespace quadsmc::clitest
