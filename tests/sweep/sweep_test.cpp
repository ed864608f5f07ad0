// Determinism of whole sweeps: same bytes for any thread count, shard split or interruption;
// each sample is exactly the scenario with its drawn values (docs/sweeps.md).
#include "quadsmc/sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/sweep/random.hpp"
#include "test_helpers.hpp"

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;
const char* const kOutputs[] = {"samples.csv", "summary.json", "sweep.json"};

class SweepRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    plan_ = new SweepPlan(PlanSweepFile(test::DataFile("small.toml")));
    tmp_ = new test::TempDir("lib");
    // The reference: one uninterrupted, single-threaded, unsharded run.
    SweepOptions o;
    o.threads = 1;
    o.out = *tmp_ / "reference";
    reference_ = new SweepOutcome(RunSweep(*plan_, o));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete tmp_;
    delete plan_;
  }
  static SweepOutcome Run(const std::string& dir, unsigned threads, Shard shard = {},
                          std::uint64_t stop_after = 0) {
    SweepOptions o;
    o.threads = threads;
    o.shard = shard;
    o.out = *tmp_ / dir;
    o.stop_after = stop_after;
    return RunSweep(*plan_, o);
  }
  static void ExpectSameOutputs(const std::string& dir) {
    for (const char* f : kOutputs)
      EXPECT_EQ(test::ReadBytes(*tmp_ / dir / f), test::ReadBytes(*tmp_ / "reference" / f))
          << dir << "/" << f << " differs from the uninterrupted single-thread run";
  }
  static std::size_t JournalRows(const std::string& dir) {
    const std::string j = test::ReadBytes(*tmp_ / dir / "journal.csv");
    return static_cast<std::size_t>(std::count(j.begin(), j.end(), '\n')) - 2;
  }

  static SweepPlan* plan_;
  static test::TempDir* tmp_;
  static SweepOutcome* reference_;
};
SweepPlan* SweepRuns::plan_ = nullptr;
test::TempDir* SweepRuns::tmp_ = nullptr;
SweepOutcome* SweepRuns::reference_ = nullptr;

TEST_F(SweepRuns, TheReferenceRunHoldsEverySampleInOrder) {
  ASSERT_TRUE(reference_->finished);
  ASSERT_EQ(reference_->results.size(), 12u);
  for (std::uint64_t k = 0; k < 12; ++k) {
    EXPECT_EQ(reference_->results[k].index, k);
    EXPECT_EQ(reference_->results[k].seed, SampleSeed(7, k));
  }
  // The test sweep is not degenerate: the drawn masses differ and ASOSMC completes.
  EXPECT_NE(reference_->results[0].drawn[0], reference_->results[1].drawn[0]);
  EXPECT_GT(reference_->summary.controllers[2].completed, 0u);
  const std::string csv = test::ReadBytes(*tmp_ / "reference" / "samples.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
}

TEST_F(SweepRuns, TwoThreadsWriteTheSameBytesAsOne) {
  Run("threads2", 2);
  ExpectSameOutputs("threads2");
}

TEST_F(SweepRuns, ThreeShardsMergedWriteTheSameBytesAsOneMachine) {
  std::vector<fs::path> dirs;
  for (std::uint64_t i = 0; i < 3; ++i) {
    const std::string d = "shard" + std::to_string(i);
    const SweepOutcome o = Run(d, 2, Shard{i, 3});
    EXPECT_EQ(o.results.size(), 4u);
    for (const SampleResult& r : o.results) EXPECT_EQ(r.index % 3, i);
    dirs.push_back(*tmp_ / d);
  }
  MergeSweeps({dirs[2], dirs[0], dirs[1]}, *tmp_ / "merged");  // any order
  ExpectSameOutputs("merged");
}

TEST_F(SweepRuns, AResumedSweepWritesTheSameBytesAsAnUninterruptedOne) {
  const SweepOutcome first = Run("resumed", 2, {}, 5);
  EXPECT_FALSE(first.finished);
  EXPECT_FALSE(fs::exists(*tmp_ / "resumed" / "samples.csv")) << "no output before the end";
  EXPECT_EQ(JournalRows("resumed"), 5u);
  const SweepOutcome second = Run("resumed", 1);
  EXPECT_TRUE(second.finished);
  EXPECT_EQ(second.resumed, 5u);
  EXPECT_EQ(second.ran, 7u);
  ExpectSameOutputs("resumed");
  // Running the finished sweep again flies nothing and rewrites the same bytes.
  const SweepOutcome third = Run("resumed", 2);
  EXPECT_EQ(third.ran, 0u);
  EXPECT_EQ(third.resumed, 12u);
  ExpectSameOutputs("resumed");
}

TEST_F(SweepRuns, ATornLastJournalLineIsDroppedAndThatSampleFlownAgain) {
  Run("torn", 1, {}, 6);
  const fs::path journal = *tmp_ / "torn" / "journal.csv";
  std::string j = test::ReadBytes(journal);
  j.resize(j.size() - 40);  // cut the last row in the middle, as a kill during write would
  test::WriteBytes(journal, j);
  const SweepOutcome o = Run("torn", 2);
  EXPECT_EQ(o.resumed, 5u);
  EXPECT_EQ(o.ran, 7u);
  ExpectSameOutputs("torn");
}

TEST_F(SweepRuns, ACorruptJournalRowFailsItsChecksumAndIsFlownAgain) {
  Run("corrupt", 1, {}, 4);
  const fs::path journal = *tmp_ / "corrupt" / "journal.csv";
  std::string j = test::ReadBytes(journal);
  const std::size_t last = j.rfind('\n', j.size() - 2);
  j[last + 3] = j[last + 3] == '1' ? '2' : '1';  // one flipped digit in the last row
  test::WriteBytes(journal, j);
  const SweepOutcome o = Run("corrupt", 2);
  EXPECT_EQ(o.resumed, 3u);
  ExpectSameOutputs("corrupt");
}

TEST_F(SweepRuns, AJournalOfAnotherSweepIsNeverResumed) {
  Run("other", 1, {}, 3);
  const SweepPlan other = PlanSweepFile(test::DataFile("small.toml"), {"sweep.seed=8"});
  SweepOptions o;
  o.threads = 1;
  o.out = *tmp_ / "other";
  try {
    RunSweep(other, o);
    FAIL() << "resumed another sweep's journal";
  } catch (const SweepUsageError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to another sweep"), std::string::npos)
        << e.what();
  }
  // Nor another shard's journal of the same sweep.
  o.shard = Shard{1, 2};
  EXPECT_THROW(RunSweep(*plan_, o), SweepUsageError);
}

TEST_F(SweepRuns, MergeRefusesMissingOverlappingOrForeignShards) {
  Run("m0", 1, Shard{0, 2});
  Run("m1", 1, Shard{1, 2});
  try {
    MergeSweeps({*tmp_ / "m0"}, *tmp_ / "mx");
    FAIL() << "merged half a sweep";
  } catch (const SweepUsageError& e) {
    EXPECT_NE(std::string(e.what()).find("6 of 12 samples are in none"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(MergeSweeps({*tmp_ / "m0", *tmp_ / "m1", *tmp_ / "m0"}, *tmp_ / "mx"),
               SweepUsageError);
  const SweepPlan other = PlanSweepFile(test::DataFile("small.toml"), {"sweep.seed=9"});
  SweepOptions o;
  o.threads = 1;
  o.shard = Shard{1, 2};
  o.out = *tmp_ / "foreign";
  RunSweep(other, o);
  try {
    MergeSweeps({*tmp_ / "m0", *tmp_ / "foreign"}, *tmp_ / "mx");
    FAIL() << "merged two sweeps";
  } catch (const SweepUsageError& e) {
    EXPECT_NE(std::string(e.what()).find("different sweeps"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(*tmp_ / "mx" / "samples.csv"));
  MergeSweeps({*tmp_ / "m1", *tmp_ / "m0"}, *tmp_ / "m01");
  ExpectSameOutputs("m01");
}

TEST_F(SweepRuns, EverySampleIsTheScenarioWithItsDrawnValuesSetOnTheCommandLine) {
  // Reproduce samples from samples.csv alone: `quadsmc run FILE --set key=value ...` flies
  // exactly the sample (same metrics, bit for bit), which is how a user reruns one sample.
  const auto& cols = plan_->layout.drawn_columns;
  for (std::uint64_t k : {0u, 7u, 11u}) {
    const SampleResult& r = reference_->results[k];
    std::vector<std::string> sets;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const bool text = cols[i] == "simulation.integrator";
      sets.push_back(cols[i] + "=" + (text ? "\"" + r.drawn[i] + "\"" : r.drawn[i]));
    }
    toml::table t = scenario::ReadScenarioFile(test::DataFile("small.toml"));
    t.erase("sweep");
    for (const std::string& s : sets) scenario::ApplyOverrideAssignment(t, s);
    scenario::Scenario s = scenario::ScenarioFromTable(t, "small.toml");
    s.simulation.keep_log = false;
    for (std::size_t c = 0; c < s.controllers.size(); ++c) {
      const RunResult run = Simulate(s.simulation, s.controllers[c]);
      ASSERT_EQ(run.status, r.runs[c].status)
          << "sample " << k << " " << ControllerName(s.controllers[c]);
      std::vector<double> m(plan_->layout.metrics.names.size());
      plan_->layout.metrics.Extract(run.metrics, m.data());
      if (!run.completed()) continue;
      for (std::size_t i = 0; i < m.size(); ++i)
        EXPECT_TRUE(std::memcmp(&m[i], &r.runs[c].metrics[i], sizeof(double)) == 0 ||
                    (std::isnan(m[i]) && std::isnan(r.runs[c].metrics[i])))
            << "sample " << k << " " << plan_->layout.metrics.names[i];
    }
  }
}

TEST(SweepPlan, ASweepWithoutParametersFliesTheBaseScenarioExactly) {
  // The effective table (every default written out, [plant] explicit) must be the same
  // experiment as the file: same metrics, bit for bit, as flying the file's scenario directly.
  std::string text = test::ReadBytes(test::DataFile("small.toml"));
  text = text.substr(0, text.find("[sweep]")) + "[sweep]\nsamples = 1\n";
  const SweepPlan plan = PlanSweep(text, "base.toml");
  const SampleResult r = RunSample(plan, 0);
  SimulationConfig sim = plan.base.simulation;
  sim.keep_log = false;
  for (std::size_t c = 0; c < plan.base.controllers.size(); ++c) {
    const RunResult run = Simulate(sim, plan.base.controllers[c]);
    std::vector<double> m(plan.layout.metrics.names.size());
    plan.layout.metrics.Extract(run.metrics, m.data());
    EXPECT_EQ(run.status, r.runs[c].status);
    for (std::size_t i = 0; i < m.size(); ++i)
      EXPECT_TRUE(std::memcmp(&m[i], &r.runs[c].metrics[i], sizeof(double)) == 0 ||
                  (std::isnan(m[i]) && std::isnan(r.runs[c].metrics[i])))
          << plan.layout.metrics.names[i];
  }
}

TEST(SweepPlan, ADrawnValueOutsideItsDomainStopsTheSweepNamingTheSample) {
  // A normal distribution on a positive key can draw a negative value: the sample is rejected
  // with its index and values, never flown with a silently clamped value.
  const std::string text = test::ReadBytes(test::DataFile("small.toml"));
  const SweepPlan plan = PlanSweep(text, "small.toml",
                                   {"sweep.vary[3].key=\"plant.rotor_inertia\"",
                                    "sweep.vary[3].mean=0.0", "sweep.vary[3].std_dev=1e-4"});
  bool rejected = false;
  for (std::uint64_t k = 0; k < 12 && !rejected; ++k) {
    try {
      (void)RunSample(plan, k);
    } catch (const scenario::ScenarioError& e) {
      rejected = true;
      EXPECT_NE(std::string(e.what()).find("sample " + std::to_string(k)), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("plant.rotor_inertia"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(rejected) << "half the draws are negative: one of 12 is (fixed draws)";
}

TEST(Shard, ParsesAndRejectsBadSlices) {
  EXPECT_EQ(ParseShard("2/5").index, 2u);
  EXPECT_EQ(ParseShard("2/5").count, 5u);
  EXPECT_TRUE(ParseShard("2/5").Contains(7));
  EXPECT_FALSE(ParseShard("2/5").Contains(8));
  for (const char* bad : {"5/5", "1/0", "a/3", "1", "1/3/4", "-1/3", "", "1/2000000"})
    EXPECT_THROW(ParseShard(bad), SweepUsageError) << bad;
}

}  // namespace
}  // namespace quadsmc::sweep
