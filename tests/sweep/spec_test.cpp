// Validation of [sweep] tables: every bad specification is rejected before anything runs, with
// the sweep key path, the value and what is allowed (docs/sweeps.md "Validation").
#include <gtest/gtest.h>

#include <algorithm>
#include <ostream>
#include <string>
#include <vector>

#include "quadsmc/sweep/sweep.hpp"
#include "test_helpers.hpp"

namespace quadsmc::sweep {
namespace {

using scenario::ScenarioError;

struct BadSpec {
  const char* what;
  std::vector<std::string> overrides;  // applied to tests/sweep/data/small.toml
  std::string key_path;                // the key the error must name
  std::string message_part;            // and a part of its message
};
void PrintTo(const BadSpec& c, std::ostream* os) { *os << c.what; }

class InvalidSweepSpec : public ::testing::TestWithParam<BadSpec> {};

TEST_P(InvalidSweepSpec, IsRejectedNamingTheKeyAndValue) {
  const BadSpec& c = GetParam();
  const std::string text = test::ReadBytes(test::DataFile("small.toml"));
  try {
    (void)PlanSweep(text, "small.toml", c.overrides);
    FAIL() << c.what << ": accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key_path(), c.key_path) << c.what << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos)
        << c.what << ": message lacks '" << c.message_part << "': " << e.what();
    // Located: in the file, or in the --set that gave the bad value.
    const std::string what = e.what();
    EXPECT_TRUE(what.rfind("small.toml", 0) == 0 || what.rfind("(--set ", 0) == 0) << what;
  }
}

const BadSpec kBadSpecs[] = {
    {"unknown scenario key",
     {"sweep.vary[0].key=\"plant.mas\""},
     "sweep.vary[0].key",
     "did you mean 'plant.mass'"},
    {"unknown sweep key", {"sweep.sample=10"}, "sweep.sample", "did you mean 'sweep.samples'"},
    {"unknown entry key", {"sweep.vary[4].maximum=1.0"}, "sweep.vary[4].maximum", "unknown key"},
    {"empty uniform range", {"sweep.vary[4].max=-0.3"}, "sweep.vary[4].max", "range is empty"},
    {"reversed uniform range", {"sweep.vary[4].max=-0.5"}, "sweep.vary[4].max", "> min (-0.3)"},
    {"negative std dev",
     {"sweep.vary[3].std_dev=-0.2"},
     "sweep.vary[3].std_dev",
     "= -0.2: must be finite and > 0"},
    {"zero std dev", {"sweep.vary[3].std_dev=0.0"}, "sweep.vary[3].std_dev", "finite and > 0"},
    {"more samples than the limit",
     {"sweep.samples=1000002"},
     "sweep.samples",
     "at most 1000000 samples"},
    {"zero samples", {"sweep.samples=0"}, "sweep.samples", "in [1, 1000000]"},
    {"samples not a multiple of the grid",
     {"sweep.samples=25"},
     "sweep.samples",
     "a multiple of the grid size (2 points)"},
    {"empty choice", {"sweep.vary[5].values=[]"}, "sweep.vary[5].values", "non-empty array"},
    {"choice value the scenario rejects",
     {"sweep.vary[5].values=[\"ode3\", \"ode7\"]"},
     "sweep.vary[5].key",
     "ode7"},
    {"relative percent out of range",
     {"sweep.vary[0].percent=150.0"},
     "sweep.vary[0].percent",
     "open interval (0, 100)"},
    {"unknown distribution",
     {"sweep.vary[0].distribution=\"gauss\""},
     "sweep.vary[0].distribution",
     "\"uniform\", \"normal\""},
    {"numeric distribution on a string key",
     {"sweep.vary[4].key=\"simulation.integrator\""},
     "sweep.vary[4].key",
     "use distribution = \"choice\""},
    {"bound outside the key's domain",
     {"sweep.vary[4].key=\"plant.arm_length\""},
     "sweep.vary[4].key",
     "plant.arm_length = -0.3"},
    {"log_uniform through zero",
     {"sweep.vary[2].min=-0.01"},
     "sweep.vary[2].min",
     "> 0 (log_uniform)"},
    {"truncated normal without mass",
     {"sweep.vary[1].min=1.0", "sweep.vary[1].max=1.1"},
     "sweep.vary[1].max",
     "holds a probability of 0"},
    {"a key drawn twice",
     {"sweep.grid[0].key=\"plant.mass\"", "sweep.grid[0].values=[0.05, 0.06]"},
     "sweep.grid[0].key",
     "a key no other sweep entry draws"},
    {"negative seed", {"sweep.seed=-1"}, "sweep.seed", "an integer in [0, "},
    {"unknown compare metric",
     {"sweep.compare=[\"whole.x.rms\"]"},
     "sweep.compare[0]",
     "did you mean \"whole.x.rmse\""},
    {"a missing bound", {"sweep.vary[4].min=\"low\""}, "sweep.vary[4].min", "a finite number"},
    {"too many bootstrap resamples",
     {"sweep.bootstrap=100001"},
     "sweep.bootstrap",
     "in [0, 100000]"},
    {"a scenario error outside [sweep]", {"vehicle.mass=-1.0"}, "vehicle.mass", "[1e-06, 1e+06]"},
};

INSTANTIATE_TEST_SUITE_P(Sweep, InvalidSweepSpec, ::testing::ValuesIn(kBadSpecs),
                         [](const ::testing::TestParamInfo<BadSpec>& p) {
                           return test::TestName(p.param.what);
                         });

TEST(SweepSpec, AnErrorInTheFileNamesItsLineAndColumn) {
  std::string text = test::ReadBytes(test::DataFile("small.toml"));
  const std::size_t at = text.find("std_dev = 0.2");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "std_dev = -0.2");
  const auto line =
      static_cast<std::uint32_t>(std::count(text.begin(), text.begin() + at, '\n') + 1);
  try {
    (void)PlanSweep(text, "bad.toml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), line);
    EXPECT_EQ(e.column(), 11u);
    EXPECT_EQ(std::string(e.what()), "bad.toml:" + std::to_string(line) +
                                         ":11: error: sweep.vary[3].std_dev = -0.2: must be "
                                         "finite and > 0");
  }
}

TEST(SweepSpec, AScenarioWithoutASweepTableIsRejected) {
  try {
    (void)PlanSweep("name = \"x\"\n", "plain.toml");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key_path(), "sweep");
    EXPECT_NE(std::string(e.what()).find("needs [sweep]"), std::string::npos) << e.what();
  }
}

TEST(SweepSpec, TheTestScenarioIsValidAndReadAsWritten) {
  const SweepPlan plan = PlanSweepFile(test::DataFile("small.toml"));
  EXPECT_EQ(plan.spec.samples, 12u);
  EXPECT_EQ(plan.spec.seed, 7u);
  ASSERT_EQ(plan.spec.parameters.size(), 6u);
  EXPECT_EQ(plan.spec.parameters[0].kind, DistributionKind::kRelative);
  // The relative perturbation found its nominal value in the effective scenario's [plant].
  EXPECT_EQ(plan.spec.parameters[0].nominal, plan.base.simulation.plant.mass);
  EXPECT_EQ(plan.spec.GridPoints(), 2u);
  EXPECT_EQ(plan.layout.controllers, (std::vector<std::string>{"csmc", "sosmc", "asosmc"}));
  // Default compare: the six axis RMSEs over the first window.
  EXPECT_EQ(plan.spec.compare.front(), "whole.x.rmse");
  EXPECT_EQ(plan.spec.compare.size(), 6u);
}

TEST(SweepSpec, TheHashChangesWithTheScenarioAndTheSpecButNotTheFileName) {
  const std::string text = test::ReadBytes(test::DataFile("small.toml"));
  const std::string h = PlanSweep(text, "a/small.toml").hash;
  EXPECT_EQ(PlanSweep(text, "b/other-name.toml").hash, h);
  EXPECT_NE(PlanSweep(text, "small.toml", {"sweep.seed=8"}).hash, h);
  EXPECT_NE(PlanSweep(text, "small.toml", {"simulation.duration=5.0"}).hash, h);
}

}  // namespace
}  // namespace quadsmc::sweep

namespace quadsmc::sweep {
namespace {

// The small sweep with sensor noise on and its seed drawn per sample.
std::string WithDrawnSensorSeed(const std::string& key) {
  return test::ReadBytes(test::DataFile("small.toml")) +
         "\n[[sweep.vary]]\nkey = \"" + key + "\"\ndistribution = \"seed\"\n" +
         "\n[sensors]\nposition_noise = 0.01\n";
}

TEST(SweepSpec, ASeedDistributionDrawsAFreshIntegerPerSample) {
  const SweepPlan plan = PlanSweep(WithDrawnSensorSeed("sensors.seed"), "small.toml", {});
  std::vector<std::string> seeds;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const std::vector<Assignment> a = DrawSample(plan.spec, k);
    const auto it = std::find_if(a.begin(), a.end(),
                                 [](const Assignment& x) { return x.key == "sensors.seed"; });
    ASSERT_NE(it, a.end());
    // A decimal integer in [0, 2^63 - 1]: what a TOML integer holds.
    const std::string& v = it->toml_text;
    ASSERT_FALSE(v.empty());
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; })) << v;
    EXPECT_LE(std::stoull(v), 0x7FFFFFFFFFFFFFFFULL);
    // The same sample draws the same seed again.
    const std::vector<Assignment> again = DrawSample(plan.spec, k);
    EXPECT_TRUE(std::any_of(again.begin(), again.end(), [&](const Assignment& x) {
      return x.key == "sensors.seed" && x.toml_text == v;
    }));
    seeds.push_back(v);
  }
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::unique(seeds.begin(), seeds.end()), seeds.end()) << "two samples share a seed";
}

TEST(SweepSpec, ASeedDistributionNeedsAnIntegerKey) {
  try {
    (void)PlanSweep(WithDrawnSensorSeed("sensors.position_noise"), "small.toml", {});
    FAIL() << "a float key accepted a seed draw";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("an integer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadsmc::sweep
