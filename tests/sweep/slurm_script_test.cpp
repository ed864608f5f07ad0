// The Slurm job writer's pure functions: the scripts run by bash as Slurm would run them (a
// stand-in quadsmc prints the arguments it receives), their #SBATCH lines, the estimate's
// arithmetic, the settings' ranges and the job folder rule.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "quadsmc/sweep/slurm.hpp"
#include "test_helpers.hpp"

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;

// small.toml: 12 samples, 3 controllers; an override with a blank and a quote checks the quoting.
const std::vector<std::string> kOverrides = {"sweep.seed=3", "description=\"it's a test\""};

SweepPlan Plan(const std::vector<std::string>& overrides = kOverrides) {
  return PlanSweepFile(test::DataFile("small.toml"), overrides);
}

using test::HasLine;
using test::Lines;
using test::RunScript;

class SlurmScripts : public ::testing::Test {
 protected:
  void SetUp() override {
    // A stand-in for the binary: one argument a line.
    paths_.quadsmc = tmp_ / "bin" / "quadsmc";
    fs::create_directories(paths_.quadsmc.parent_path());
    test::WriteBytes(paths_.quadsmc, "#!/bin/bash\nprintf '%s\\n' \"$@\"\n");
    fs::permissions(paths_.quadsmc, fs::perms::owner_all);
    paths_.dir = tmp_ / "job";
    fs::create_directories(paths_.dir);
    settings_ = {4, 2, 3, true};
    cost_ = {0.5, "given", 100 * 1024 * 1024};
  }
  test::TempDir tmp_{"slurm-scripts"};
  SweepPlan plan_ = Plan();
  SlurmPaths paths_;
  SlurmSettings settings_;
  FlightCost cost_;
};

TEST_F(SlurmScripts, TheArrayHasOneRequeueableTaskPerShardAndTheEstimatedLimits) {
  const SlurmEstimate e = EstimateSlurmJobs(plan_, settings_, cost_);
  const std::string s = SlurmArrayScript(plan_, settings_, e, paths_);
  EXPECT_TRUE(s.starts_with("#!/bin/bash\n"));
  EXPECT_TRUE(HasLine(s, "#SBATCH --array=0-3%2")) << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --cpus-per-task=3")) << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --requeue")) << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --open-mode=append")) << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --time=00:11:00")) << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --mem=256M")) << s;
  EXPECT_TRUE(HasLine(s, "#SBATCH --output=" + paths_.dir.string() + "/logs/shard-%a.out")) << s;
  // Every line of the estimate, as a comment above the #SBATCH lines (sbatch stops reading
  // options at the first command).
  for (const std::string& l : e.lines) EXPECT_TRUE(HasLine(s, "# " + l)) << l;
  EXPECT_LT(s.find("# Estimate per task"), s.find("#SBATCH"));
}

TEST_F(SlurmScripts, OneShardIsAnArrayOfTheOneIndex) {
  const SlurmSettings one{1, 1, 2, true};
  const std::string s =
      SlurmArrayScript(plan_, one, EstimateSlurmJobs(plan_, one, cost_), paths_);
  EXPECT_TRUE(HasLine(s, "#SBATCH --array=0")) << s;
  EXPECT_NE(s.find("--shard \"${task}/1\""), std::string::npos) << s;
}

TEST_F(SlurmScripts, ATaskRunsItsShardIntoItsOwnFolderWithItsCpus) {
  const SlurmEstimate e = EstimateSlurmJobs(plan_, settings_, cost_);
  const fs::path script = tmp_ / "array.sh";
  test::WriteBytes(script, SlurmArrayScript(plan_, settings_, e, paths_));
  const auto [code, args] = RunScript(
      script, "SLURM_ARRAY_TASK_ID=2 SLURM_CPUS_PER_TASK=3", tmp_ / "args.txt");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(args, Lines({"sweep", (paths_.dir / "scenario.toml").string(), "--set",
                         "sweep.seed=3", "--set", "description=\"it's a test\"", "--shard",
                         "2/4", "--threads", "3", "--out", (paths_.dir / "shard-2").string(),
                         "--no-plot"}));
}

TEST_F(SlurmScripts, TheArrayScriptOutsideAJobArrayStopsBeforeRunningAnything) {
  const SlurmEstimate e = EstimateSlurmJobs(plan_, settings_, cost_);
  const fs::path script = tmp_ / "array.sh";
  test::WriteBytes(script, SlurmArrayScript(plan_, settings_, e, paths_));
  const auto [code, args] = RunScript(script, "", tmp_ / "args.txt");
  EXPECT_NE(code, 0);
  EXPECT_EQ(args, "");
}

TEST_F(SlurmScripts, TheMergeJobMergesEveryShardFolderIntoMerged) {
  for (const bool plot : {true, false}) {
    settings_.plot = plot;
    const SlurmEstimate e = EstimateSlurmJobs(plan_, settings_, cost_);
    const std::string s = SlurmMergeScript(plan_, settings_, e, paths_);
    EXPECT_TRUE(HasLine(s, "#SBATCH --output=" + paths_.dir.string() + "/logs/merge.out")) << s;
    EXPECT_TRUE(HasLine(s, "#SBATCH --time=00:11:00")) << s;
    EXPECT_EQ(s.find("--requeue"), std::string::npos);
    const fs::path script = tmp_ / "merge.sh";
    test::WriteBytes(script, s);
    const auto [code, args] = RunScript(script, "", tmp_ / "args.txt");
    EXPECT_EQ(code, 0);
    std::vector<std::string> want = {"merge"};
    for (int i = 0; i < 4; ++i) want.push_back((paths_.dir / ("shard-" + std::to_string(i))).string());
    want.insert(want.end(), {"--out", (paths_.dir / "merged").string()});
    if (!plot) want.push_back("--no-plot");
    EXPECT_EQ(args, Lines(want)) << "plot " << plot;
  }
}

TEST_F(SlurmScripts, TheMergeIsSubmittedAfterEveryTaskSucceeded) {
  const std::vector<std::string> c = SlurmSubmitCommands(paths_);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], "array=$(sbatch --parsable " + paths_.dir.string() + "/sweep-array.sh)");
  EXPECT_EQ(c[1], "merge=$(sbatch --parsable --dependency=afterok:${array%%;*} " +
                      paths_.dir.string() + "/merge.sh)");
  // submit.sh runs them: with a stand-in sbatch that prints a job id, as --parsable does.
  const fs::path bin = tmp_ / "sbatch-bin";
  fs::create_directories(bin);
  test::WriteBytes(bin / "sbatch",
                   "#!/bin/bash\necho \"$*\" >> " + (tmp_ / "calls.txt").string() +
                       "\necho \"$(( $(wc -l < " + (tmp_ / "calls.txt").string() +
                       ") + 40 ));cluster\"\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const fs::path submit = tmp_ / "submit.sh";
  test::WriteBytes(submit, SlurmSubmitScript(plan_, paths_));
  const int status = std::system(("PATH=" + bin.string() + ":/usr/bin:/bin bash " +
                                  submit.string() + " > " + (tmp_ / "out.txt").string())
                                     .c_str());
  EXPECT_EQ(status, 0);
  EXPECT_EQ(test::ReadBytes(tmp_ / "calls.txt"),
            "--parsable " + paths_.dir.string() + "/sweep-array.sh\n--parsable " +
                "--dependency=afterok:41 " + paths_.dir.string() + "/merge.sh\n");
  EXPECT_NE(test::ReadBytes(tmp_ / "out.txt").find("array job 41, merge job 42"),
            std::string::npos);
}

TEST(SlurmEstimate, TimeIsTheLargestShardsFlightsPerThreadDoubledPlusTenMinutes) {
  const SweepPlan plan = Plan();  // 12 samples, 3 controllers
  // 5 shards: the largest holds ceil(12 / 5) = 3 samples; on 2 threads 2 rounds of 3 flights
  // of 40 s = 240 s; the limit 2 x 240 s + 600 s = 1080 s = 18 min.
  const SlurmEstimate e = EstimateSlurmJobs(plan, {5, 5, 2, true}, {40.0, "given", 0});
  EXPECT_EQ(e.samples_per_task, 3u);
  EXPECT_DOUBLE_EQ(e.task_seconds, 240.0);
  EXPECT_EQ(e.task_minutes, 18u);
  EXPECT_NE(e.lines[0].find("3 samples on 2 threads: 2 samples per thread x 3 controllers x 40 s "
                            "per flight = 240 s"),
            std::string::npos)
      << e.lines[0];
  // A small job asks for the 256 MiB floor; a large measured peak for twice it, in 64 MiB steps.
  EXPECT_EQ(e.task_mib, 256u);
  const SlurmEstimate big = EstimateSlurmJobs(plan, {5, 5, 2, true}, {40.0, "given", 1000u << 20});
  EXPECT_GE(big.task_mib, 2000u);
  EXPECT_LT(big.task_mib, 2000u + 64u + 64u);
  EXPECT_EQ(big.task_mib % 64, 0u);
}

TEST(SlurmEstimate, SlurmTimeIsHoursMinutesAndDaysFromOneDayOn) {
  EXPECT_EQ(SlurmTime(11), "00:11:00");
  EXPECT_EQ(SlurmTime(59), "00:59:00");
  EXPECT_EQ(SlurmTime(61), "01:01:00");
  EXPECT_EQ(SlurmTime(24 * 60 + 90), "1-01:30:00");
}

struct BadSettings {
  std::string what;
  SlurmSettings settings;
  std::string message;
};

class SlurmSettingsRejected : public ::testing::TestWithParam<BadSettings> {};

TEST_P(SlurmSettingsRejected, NamingTheOptionItsValueAndTheRange) {
  const SweepPlan plan = Plan();
  try {
    CheckSlurmSettings(GetParam().settings, plan);
    FAIL() << "accepted";
  } catch (const SweepUsageError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SlurmSettingsRejected,
    ::testing::Values(
        BadSettings{"no shards", {0, 1, 1, true}, "--shards 0: must be in [1, 12]"},
        BadSettings{"more shards than samples", {13, 1, 1, true}, "--shards 13: must be in [1, 12]"},
        BadSettings{"negative shards", {-2, 1, 1, true}, "--shards -2: must be in [1, 12]"},
        BadSettings{"no running task", {4, 0, 1, true}, "--max-running 0: must be in [1, N] = [1, 4]"},
        BadSettings{"more running than tasks", {4, 5, 1, true}, "--max-running 5: must be in [1, N] = [1, 4]"},
        BadSettings{"no cpu", {4, 4, 0, true}, "--cpus-per-task 0: must be in [1, 4096]"}),
    [](const ::testing::TestParamInfo<BadSettings>& p) { return test::TestName(p.param.what); });

TEST(SlurmSettings, TheLargestValuesAreAccepted) {
  const SweepPlan plan = Plan();
  EXPECT_NO_THROW(CheckSlurmSettings({12, 12, 4096, true}, plan));
  EXPECT_NO_THROW(CheckSlurmSettings({1, 1, 1, true}, plan));
}

TEST(SlurmJobFolder, NewEmptyOrThisJobsFolderOnly) {
  test::TempDir tmp("slurm-folder");
  const SweepPlan plan = Plan();
  const SlurmSettings four{4, 4, 1, true};
  EXPECT_EQ(SlurmJobFolderProblem(tmp / "new", plan, four), "");
  fs::create_directories(tmp / "empty");
  EXPECT_EQ(SlurmJobFolderProblem(tmp / "empty", plan, four), "");
  test::WriteBytes(tmp / "file", "x");
  EXPECT_NE(SlurmJobFolderProblem(tmp / "file", plan, four).find("is not a folder"),
            std::string::npos);
  fs::create_directories(tmp / "other");
  test::WriteBytes(tmp / "other" / "notes.txt", "mine");
  EXPECT_NE(SlurmJobFolderProblem(tmp / "other", plan, four).find("holds no slurm.json"),
            std::string::npos);
  fs::create_directories(tmp / "job");
  test::WriteBytes(tmp / "job" / "slurm.json", SlurmJobManifestJson(plan, four));
  EXPECT_EQ(SlurmJobFolderProblem(tmp / "job", plan, four), "");
  EXPECT_NE(SlurmJobFolderProblem(tmp / "job", plan, {3, 3, 1, true}).find("--shards 4; --shards 3"),
            std::string::npos);
  const SweepPlan other = Plan({"sweep.seed=4"});
  EXPECT_NE(SlurmJobFolderProblem(tmp / "job", other, four).find("is the job folder of sweep " +
                                                                 plan.hash),
            std::string::npos);
  test::WriteBytes(tmp / "job" / "slurm.json", "{\"format\": \"something else\"}");
  EXPECT_NE(SlurmJobFolderProblem(tmp / "job", plan, four).find("is not a job manifest"),
            std::string::npos);
}

TEST(SlurmWords, PathsAndJobIds) {
  EXPECT_EQ(ShellWord("/a/b-c_d.e"), "/a/b-c_d.e");
  EXPECT_EQ(ShellWord("a b"), "'a b'");
  EXPECT_EQ(ShellWord("it's"), "'it'\\''s'");
  EXPECT_EQ(ShellWord(""), "''");
  EXPECT_EQ(SlurmPathProblem("/scratch/me/job-1"), "");
  EXPECT_NE(SlurmPathProblem("/scratch/my job").find("holds ' '"), std::string::npos);
  EXPECT_NE(SlurmPathProblem("/scratch/100%").find("holds '%'"), std::string::npos);
  EXPECT_EQ(ParsableJobId("123\n"), "123");
  EXPECT_EQ(ParsableJobId("123;cluster\n"), "123");
  EXPECT_EQ(ParsableJobId("sbatch: error: x\n"), "");
  EXPECT_EQ(ParsableJobId(""), "");
}

}  // namespace
}  // namespace quadsmc::sweep
