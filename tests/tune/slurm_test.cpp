// The tuning's Slurm job writer: the script run by bash as Slurm would run it (a stand-in
// quadsmc prints the arguments it receives), its #SBATCH lines, the estimate's arithmetic
// against hand-computed values, the settings' range and the job folder rule it shares with
// the sweep's job.
#include "quadsmc/tune/slurm.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../sweep/test_helpers.hpp"
#include "tune_test_text.hpp"

namespace quadsmc::tune {
namespace {

namespace fs = std::filesystem;
using sweep::test::HasLine;
using sweep::test::Lines;
using sweep::test::ReadBytes;
using sweep::test::RunScript;
using sweep::test::TempDir;
using sweep::test::WriteBytes;

/// The small tuning, [tune] keys set by `overrides`.
TunePlan Plan(const std::vector<std::string>& overrides = {}, bool asosmc = false) {
  return PlanTune(test::SmallTuneText(asosmc), "small-tune.toml", overrides);
}

const sweep::FlightCost kHalfSecond{0.5, "given", 100u << 20};

TEST(TuneSlurmEstimate, OneControllerOfCmaesFliesItsCandidatesOneAfterAnother) {
  // 10 evaluations x 1 flight + 2 comparison flights = 12 flights, one at a time whatever the
  // threads: 12 x 0.5 s = 6 s; the limit 2 x 6 s + 600 s = 612 s, 11 whole minutes.
  const TuneSlurmEstimate e = EstimateTuneSlurmJob(Plan(), {4, true}, kHalfSecond);
  EXPECT_EQ(e.flights, 12u);
  EXPECT_EQ(e.at_once, 1u);
  EXPECT_EQ(e.flights_per_thread, 12u);
  EXPECT_DOUBLE_EQ(e.seconds, 6.0);
  EXPECT_EQ(e.minutes, 11u);
  EXPECT_NE(e.lines[0].find("1 controller x 10 evaluations x 1 flight (the scenario itself, "
                            "tune.samples = 0) + 2 comparison flights per controller = 12 flights"),
            std::string::npos)
      << e.lines[0];
  EXPECT_NE(e.lines[1].find("1 at once: 12 flights on the busiest thread x 0.5 s per flight = 6 s"),
            std::string::npos)
      << e.lines[1];
}

TEST(TuneSlurmEstimate, APsoSwarmOfSamplesIsSpreadOverTheThreads) {
  // 20 evaluations x 4 samples: 82 flights; a swarm of 5 x 4 flights = 20 at once at most.
  const TunePlan plan = Plan({"tune.algorithm=\"pso\"", "tune.samples=4", "tune.budget=20"});
  EXPECT_EQ(TuneParallelFlights(plan), 20u);
  // 8 threads: 4 swarms x ceil(20 / 8) = 3 rounds + 2 = 14 flights, 7 s.
  TuneSlurmEstimate e = EstimateTuneSlurmJob(plan, {8, true}, kHalfSecond);
  EXPECT_EQ(e.flights, 82u);
  EXPECT_EQ(e.at_once, 8u);
  EXPECT_EQ(e.flights_per_thread, 14u);
  EXPECT_DOUBLE_EQ(e.seconds, 7.0);
  // 64 threads: no more than 20 busy; 4 rounds + 2 = 6 flights, 3 s.
  e = EstimateTuneSlurmJob(plan, {64, true}, kHalfSecond);
  EXPECT_EQ(e.at_once, 20u);
  EXPECT_EQ(e.flights_per_thread, 6u);
  EXPECT_DOUBLE_EQ(e.seconds, 3.0);
  EXPECT_NE(e.lines[2].find("more than 20 do not shorten it"), std::string::npos) << e.lines[2];
}

TEST(TuneSlurmEstimate, SeveralControllersTakeAThreadEach) {
  // 2 controllers x (10 evaluations x 4 samples + 2) = 84 flights, 42 per controller; flight 2 s.
  const TunePlan plan = Plan({"tune.samples=4"}, true);
  ASSERT_EQ(plan.spec.controllers.size(), 2u);
  const sweep::FlightCost two{2.0, "given", 0};
  // One thread flies both: 84 x 2 s = 168 s; 2 x 168 s + 600 s = 936 s, 16 minutes.
  TuneSlurmEstimate e = EstimateTuneSlurmJob(plan, {1, true}, two);
  EXPECT_EQ(e.flights, 84u);
  EXPECT_EQ(e.flights_per_thread, 84u);
  EXPECT_DOUBLE_EQ(e.seconds, 168.0);
  EXPECT_EQ(e.minutes, 16u);
  // Four threads: two busy, 42 x 2 s = 84 s; 768 s, 13 minutes.
  e = EstimateTuneSlurmJob(plan, {4, true}, two);
  EXPECT_EQ(e.at_once, 2u);
  EXPECT_EQ(e.flights_per_thread, 42u);
  EXPECT_DOUBLE_EQ(e.seconds, 84.0);
  EXPECT_EQ(e.minutes, 13u);
  // Memory: 2 x (peak + 20 rows of (2 gains + 5 columns) x 96 bytes), 64 MiB steps, >= 256 MiB.
  EXPECT_EQ(e.mib, 256u);
  EXPECT_NE(e.lines[5].find("20 evaluations x 672 bytes"), std::string::npos) << e.lines[5];
  e = EstimateTuneSlurmJob(plan, {4, true}, {2.0, "given", 1000u << 20});
  EXPECT_EQ(e.mib, 2048u);  // 2 x 1000.01 MiB = 2000.03 MiB: 32 steps of 64 MiB
}

class TuneSlurmScripts : public ::testing::Test {
 protected:
  void SetUp() override {
    paths_.quadsmc = tmp_ / "bin" / "quadsmc";
    fs::create_directories(paths_.quadsmc.parent_path());
    WriteBytes(paths_.quadsmc, "#!/bin/bash\nprintf '%s\\n' \"$@\"\n");
    fs::permissions(paths_.quadsmc, fs::perms::owner_all);
    paths_.dir = tmp_ / "job";
    fs::create_directories(paths_.dir);
  }
  TempDir tmp_{"tune-slurm-scripts"};
  // An override with a blank and a quote checks the quoting.
  TunePlan plan_ = Plan({"tune.seed=4", "description=\"it's a test\""});
  sweep::SlurmPaths paths_;
};

TEST_F(TuneSlurmScripts, OneExclusiveRequeueableJobWithTheEstimatedLimits) {
  const TuneSlurmSettings settings{6, true};
  const TuneSlurmEstimate e = EstimateTuneSlurmJob(plan_, settings, kHalfSecond);
  const std::string s = TuneSlurmScript(plan_, settings, e, paths_);
  EXPECT_TRUE(s.starts_with("#!/bin/bash\n"));
  for (const char* line : {"#SBATCH --job-name=quadsmc-small-sweep-tune", "#SBATCH --nodes=1",
                           "#SBATCH --ntasks=1", "#SBATCH --exclusive", "#SBATCH --mincpus=6",
                           "#SBATCH --time=00:11:00", "#SBATCH --mem=256M", "#SBATCH --requeue",
                           "#SBATCH --open-mode=append"})
    EXPECT_TRUE(HasLine(s, line)) << line << "\n" << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --output=" + paths_.dir.string() + "/logs/tune.out")) << s;
  EXPECT_EQ(s.find("--array"), std::string::npos);
  // The estimate above the #SBATCH lines (sbatch stops reading options at the first command).
  for (const std::string& l : e.lines) EXPECT_TRUE(HasLine(s, "# " + l)) << l;
  EXPECT_LT(s.find("# Estimate: "), s.find("#SBATCH"));
  EXPECT_NE(s.find(paths_.dir.string() + "/tune/{tuned.toml, tune.json, <controller>/history.csv}"),
            std::string::npos);
}

TEST_F(TuneSlurmScripts, TheJobTunesTheFrozenCopyOnEveryCoreOfItsNode) {
  for (const bool plot : {true, false}) {
    const TuneSlurmSettings settings{6, plot};
    const fs::path script = tmp_ / "tune.sh";
    WriteBytes(script, TuneSlurmScript(plan_, settings,
                                       EstimateTuneSlurmJob(plan_, settings, kHalfSecond), paths_));
    std::vector<std::string> want = {"tune", (paths_.dir / "scenario.toml").string(), "--set",
                                     "tune.seed=4", "--set", "description=\"it's a test\"",
                                     "--threads", "16", "--out", (paths_.dir / "tune").string()};
    if (!plot) want.push_back("--no-plot");
    auto [code, args] = RunScript(script, "SLURM_CPUS_ON_NODE=16", tmp_ / "args.txt");
    EXPECT_EQ(code, 0);
    EXPECT_EQ(args, Lines(want));
    // Outside Slurm (bash tune.sh): the threads the estimate assumed.
    want[7] = "6";
    std::tie(code, args) = RunScript(script, "", tmp_ / "args.txt");
    EXPECT_EQ(code, 0);
    EXPECT_EQ(args, Lines(want));
  }
}

TEST_F(TuneSlurmScripts, SubmitShSubmitsTheJobAndSaysWhereTheResultsWillBe) {
  EXPECT_EQ(TuneSubmitCommands(paths_),
            std::vector<std::string>{"job=$(sbatch --parsable " + paths_.dir.string() +
                                     "/tune.sh)"});
  const fs::path bin = tmp_ / "sbatch-bin";
  fs::create_directories(bin);
  WriteBytes(bin / "sbatch", "#!/bin/bash\necho \"$*\" >> " + (tmp_ / "calls.txt").string() +
                                 "\necho '77;cluster'\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const fs::path submit = tmp_ / "submit.sh";
  WriteBytes(submit, TuneSubmitScript(plan_, paths_));
  const auto [code, out] = RunScript(submit, "PATH=" + bin.string() + ":/usr/bin:/bin",
                                     tmp_ / "out.txt");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(ReadBytes(tmp_ / "calls.txt"), "--parsable " + paths_.dir.string() + "/tune.sh\n");
  EXPECT_EQ(out, "tune job 77: the results will be in " + paths_.dir.string() + "/tune\n");
}

TEST(TuneSlurmSettings, ThreadsInOneTo4096) {
  for (const std::int64_t t : {0, -1, 4097}) {
    try {
      CheckTuneSlurmSettings({t, true});
      FAIL() << t << " accepted";
    } catch (const TuneUsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--threads " + std::to_string(t) +
                                           ": must be in [1, 4096]"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(CheckTuneSlurmSettings({1, true}));
  EXPECT_NO_THROW(CheckTuneSlurmSettings({4096, true}));
}

TEST(TuneSlurmJobFolder, ThisTuningsFolderOnlyNeverASweepsOrAnotherTunings) {
  TempDir tmp("tune-slurm-folder");
  const TunePlan plan = Plan();
  const sweep::SlurmJob job = TuneSlurmJob(plan);
  fs::create_directories(tmp / "job");
  WriteBytes(tmp / "job" / "slurm.json", sweep::SlurmJobManifestJson(job));
  EXPECT_EQ(sweep::SlurmJobFolderProblem(tmp / "job", job), "");
  const TunePlan other = Plan({"tune.seed=4"});
  EXPECT_NE(sweep::SlurmJobFolderProblem(tmp / "job", TuneSlurmJob(other))
                .find("is the job folder of tuning " + plan.hash + "; this is tuning " +
                      other.hash),
            std::string::npos);
  // A sweep's job folder and a tuning's are not each other's.
  const sweep::SweepPlan sweep_plan = sweep::PlanSweepFile(sweep::test::DataFile("small.toml"));
  const sweep::SlurmSettings four{4, 4, 1, true};
  EXPECT_NE(sweep::SlurmJobFolderProblem(tmp / "job", sweep_plan, four)
                .find("is the job folder of a tuning; this is a sweep"),
            std::string::npos);
  fs::create_directories(tmp / "sweep");
  WriteBytes(tmp / "sweep" / "slurm.json", sweep::SlurmJobManifestJson(sweep_plan, four));
  EXPECT_NE(sweep::SlurmJobFolderProblem(tmp / "sweep", job)
                .find("is the job folder of a sweep; this is a tuning"),
            std::string::npos);
}

}  // namespace
}  // namespace quadsmc::tune
