// `quadsmc stability` options (app/stability_cli.cpp, docs/stability.md "Options"): each numeric
// setting of the analysis is an option with its range; a value outside it is a usage error that
// names the option and the range; the horizon bounds every reduced-system run.
#include <nlohmann/json.hpp>

#include "cli_test_helpers.hpp"

namespace quadsmc::clitest {
namespace {

using nlohmann::json;

/// One ASOSMC controller on the paper's defaults: the analysis takes about 2 s, 0.1 s without
/// the closed loop.
fs::path OneController(const fs::path& d) {
  WriteText(d / "one.toml", "[[controllers]]\npreset = \"asosmc\"\n");
  return d / "one.toml";
}

struct BadOption {
  const char* name;
  std::vector<std::string> args;
  std::vector<std::string> expected;  ///< substrings of stderr (option, value, range)
};

void PrintTo(const BadOption& o, std::ostream* os) { *os << o.name; }

class StabilityBadOption : public ::testing::TestWithParam<BadOption> {};

TEST_P(StabilityBadOption, ExitsTwoNamingOptionValueAndRange) {
  const fs::path d = FreshDir(std::string("stability_bad_") + GetParam().name);
  std::vector<std::string> args = {"stability", OneController(d).string(), "--no-closed-loop"};
  args.insert(args.end(), GetParam().args.begin(), GetParam().args.end());
  const CommandResult r = RunCli(args, d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  for (const std::string& e : GetParam().expected)
    EXPECT_NE(r.err.find(e), std::string::npos) << "missing '" << e << "' in: " << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Ranges, StabilityBadOption,
    ::testing::Values(
        BadOption{"horizon_negative", {"--horizon", "-1"}, {"--horizon", "-1", "> 0"}},
        BadOption{"horizon_zero", {"--horizon", "0"}, {"--horizon", "finite and > 0"}},
        BadOption{"horizon_nan", {"--horizon", "nan"}, {"--horizon", "nan", "finite"}},
        BadOption{"horizon_overflow", {"--horizon", "1e999"}, {"--horizon", "finite and > 0"}},
        BadOption{"step_text", {"--step", "fast"}, {"--step", "fast", "a number"}},
        BadOption{"max_steps_below", {"--max-steps", "0.5"}, {"--max-steps", "in [1, 2e+09]"}},
        BadOption{"max_steps_above", {"--max-steps", "3e9"}, {"--max-steps", "in [1, 2e+09]"}},
        BadOption{"tolerance_x1", {"--tolerance-x1", "0"}, {"--tolerance-x1", "> 0"}},
        BadOption{"tolerance_x2", {"--tolerance-x2", "-0.1"}, {"--tolerance-x2", "> 0"}},
        BadOption{"min_dwell", {"--min-dwell", "-1"}, {"--min-dwell", ">= 0"}},
        BadOption{"dwell_factor", {"--dwell-factor", "inf"}, {"--dwell-factor", ">= 0"}},
        BadOption{
            "reaching_tolerance", {"--reaching-tolerance", "0"}, {"--reaching-tolerance", "> 0"}},
        BadOption{"delta1", {"--delta1", "-2"}, {"--delta1", ">= 0"}},
        BadOption{"integrator", {"--integrator", "rk45"}, {"--integrator", "rk45", "euler"}},
        BadOption{"reduced_form", {"--reduced-form", "x"}, {"--reduced-form", "paper-literal"}},
        BadOption{"min_step_above_step",
                  {"--step", "1e-5", "--min-step", "1e-4"},
                  {"--min-step = 1e-04", "must be <= --step (1e-05)"}}),
    [](const ::testing::TestParamInfo<BadOption>& i) { return std::string(i.param.name); });

TEST(StabilityOptions, HelpListsEveryOptionWithItsRange) {
  const fs::path d = FreshDir("stability_help");
  const CommandResult r = RunCli({"stability", "--help"}, d);
  EXPECT_EQ(r.exit_code, 0);
  for (const char* o :
       {"--horizon FLOAT:finite and > 0", "--step FLOAT:finite and > 0",
        "--min-step FLOAT:finite and > 0", "--max-steps FLOAT:in [1, 2e+09]",
        "--tolerance-x1 FLOAT:finite and > 0", "--tolerance-x2 FLOAT:finite and > 0",
        "--min-dwell FLOAT:finite and >= 0", "--dwell-factor FLOAT:finite and >= 0",
        "--reaching-tolerance FLOAT:finite and > 0", "--delta1 FLOAT:finite and >= 0",
        "--integrator", "--reduced-form", "--no-closed-loop", "(default 100)"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o << "\n" << r.out;
}

/// Every reduced-system measurement of a report, in a fixed order.
std::vector<json> Measurements(const json& report) {
  std::vector<json> out;
  for (const json& c : report["controllers"])
    for (const json& ch : c["channels"])
      for (const json& p : ch["points"])
        for (const char* k :
             {"reduced", "reduced_perturbed", "reaching_law", "reaching_law_perturbed"})
          if (!p[k].is_null()) out.push_back(p[k]);
  return out;
}

TEST(StabilityOptions, HorizonBoundsEveryReducedRunAndKeepsTheShorterOnes) {
  const fs::path d = FreshDir("stability_horizon");
  const std::string file = OneController(d).string();
  const CommandResult full = RunCli({"--json", "stability", file, "--no-closed-loop"}, d);
  const CommandResult cut =
      RunCli({"--json", "stability", file, "--no-closed-loop", "--horizon", "2"}, d);
  ASSERT_EQ(full.exit_code, 0) << full.err;
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  const json a = json::parse(full.out), b = json::parse(cut.out);
  const std::vector<json> ma = Measurements(a), mb = Measurements(b);
  ASSERT_EQ(ma.size(), mb.size());
  ASSERT_GT(ma.size(), 20u);
  int kept = 0, cut_off = 0;
  for (std::size_t i = 0; i < ma.size(); ++i) {
    const double h = mb[i]["horizon"].get<double>(), step = mb[i]["step"].get<double>();
    // The run is allowed min(its own cap, the horizon), and integrates no more than that.
    EXPECT_EQ(h, std::min(ma[i]["horizon"].get<double>(), 2.0)) << i;
    EXPECT_LE(mb[i]["simulated"].get<double>(), h + step) << i;
    if (ma[i]["simulated"].get<double>() <= 2.0) {
      // Ended within 2 s anyway: the same run, to the bit.
      EXPECT_EQ(mb[i]["converged"], ma[i]["converged"]) << i;
      EXPECT_EQ(mb[i]["time"], ma[i]["time"]) << i;
      EXPECT_EQ(mb[i]["simulated"], ma[i]["simulated"]) << i;
      ++kept;
    } else {
      // Needed more than 2 s (to converge and dwell, or to find it did not): not converged now.
      EXPECT_FALSE(mb[i]["converged"].get<bool>()) << i;
      cut_off += ma[i]["converged"].get<bool>() ? 1 : 0;
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_GT(cut_off, 0) << "no run that converged after 2 s: the test shows nothing";
  // The certificates do not depend on the simulation settings.
  for (std::size_t c = 0; c < a["controllers"].size(); ++c)
    for (std::size_t k = 0; k < a["controllers"][c]["channels"].size(); ++k)
      for (std::size_t p = 0; p < a["controllers"][c]["channels"][k]["points"].size(); ++p)
        EXPECT_EQ(a["controllers"][c]["channels"][k]["points"][p]["lyapunov"],
                  b["controllers"][c]["channels"][k]["points"][p]["lyapunov"]);
}

TEST(StabilityOptions, TolerancesAndClosedLoopOptionReachTheAnalysis) {
  const fs::path d = FreshDir("stability_tolerance");
  const std::string file = OneController(d).string();
  const CommandResult r = RunCli({"--json", "stability", file, "--no-closed-loop", "--horizon", "5",
                                  "--tolerance-x1", "0.02", "--tolerance-x2", "0.2"},
                                 d);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  int exact = 0;
  for (const json& m : Measurements(j)) {
    // The bands are the tolerances, raised to the chattering floor where the step cannot go lower.
    EXPECT_GE(m["tolerance_x1"].get<double>(), 0.02);
    EXPECT_GE(m["tolerance_x2"].get<double>(), 0.2);
    exact += m["tolerance_x1"].get<double>() == 0.02 ? 1 : 0;
  }
  EXPECT_GT(exact, 0);
  for (const json& c : j["controllers"]) {
    EXPECT_TRUE(c["run_status"].is_null());
    for (const json& ch : c["channels"]) EXPECT_TRUE(ch["closed_loop"].is_null());
  }
  // The report says how it was made: the options given, the defaults for the others.
  const json& s = j["settings"];
  EXPECT_EQ(s["horizon"].get<double>(), 5.0) << s.dump();
  EXPECT_EQ(s["tolerance_x1"].get<double>(), 0.02);
  EXPECT_EQ(s["tolerance_x2"].get<double>(), 0.2);
  EXPECT_EQ(s["closed_loop"].get<bool>(), false);
  EXPECT_EQ(s["integrator"].get<std::string>(), "euler");
  EXPECT_EQ(s["reduced_form"].get<std::string>(), "spec");
}

TEST(StabilityOptions, IntegratorOptionChangesTheReducedRunsOnly) {
  const fs::path d = FreshDir("stability_integrator");
  const std::string file = OneController(d).string();
  const std::vector<std::string> base = {"--json",           "stability", file,
                                         "--no-closed-loop", "--horizon", "5"};
  auto with = [&base](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    return extra;
  };
  const CommandResult plain = RunCli(base, d);
  const CommandResult euler = RunCli(with({"--integrator", "euler"}), d);
  const CommandResult rk4 = RunCli(with({"--integrator", "rk4"}), d);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(rk4.exit_code, 0) << rk4.err;
  EXPECT_EQ(euler.out, plain.out) << "euler is the library's default";
  const std::vector<json> e = Measurements(json::parse(plain.out));
  const std::vector<json> r = Measurements(json::parse(rk4.out));
  ASSERT_EQ(e.size(), r.size());
  int differ = 0;
  for (std::size_t i = 0; i < e.size(); ++i) differ += e[i]["final_x1"] != r[i]["final_x1"];
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace quadsmc::clitest
