// End-to-end: `quadsmc slurm` with a stand-in sbatch on PATH (it records its arguments and prints
// job ids as --parsable does): --dry-run submits nothing, a submission passes the array's id to
// the merge's afterok, bad input exits 2 and writes nothing; `quadsmc merge` names the shards
// that are missing. tests/cluster/slurm_test.sh runs the same on a live scheduler.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;

using test::kCli;
using test::Result;

class SlurmCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kCli == nullptr) GTEST_SKIP() << "the quadsmc CLI is not built (QUADSMC_BUILD_CLI=OFF)";
    fs::create_directories(tmp_ / "bin");
    // The stand-in: one line of arguments per call; the n-th call prints the job id 100 + n.
    test::WriteBytes(tmp_ / "bin" / "sbatch",
                     "#!/bin/bash\necho \"$*\" >> " + Calls().string() + "\necho \"$(( $(wc -l < " +
                         Calls().string() + ") + 100 ))\"\n");
    fs::permissions(tmp_ / "bin" / "sbatch", fs::perms::owner_all);
  }
  fs::path Calls() const { return tmp_ / "sbatch-calls.txt"; }
  /// Runs quadsmc with PATH = `path` (the stand-in's folder, or one without sbatch).
  Result Run(const std::vector<std::string>& args, const std::string& path) {
    const fs::path out = tmp_ / "stdout.txt", err = tmp_ / "stderr.txt";
    const int code = test::Wait(test::Spawn(kCli, args, out, err, path.c_str()));
    return {code, test::ReadBytes(out), test::ReadBytes(err)};
  }
  Result Slurm(const fs::path& dir, std::vector<std::string> extra,
               const std::string& path_kind = "stand-in") {
    std::vector<std::string> a = {"slurm", test::DataFile("small.toml").string(), dir.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    // Without the stand-in, a PATH with no sbatch at all (this machine may have a real one).
    return Run(a, path_kind == "stand-in" ? (tmp_ / "bin").string() + ":/usr/bin:/bin"
                                          : (tmp_ / "no-bin").string());
  }
  test::TempDir tmp_{"slurm-cli"};
};

TEST_F(SlurmCli, DryRunWritesTheScriptsAndSubmitsNothing) {
  const fs::path job = tmp_ / "job";
  const Result r = Slurm(job, {"--shards", "4", "--max-running", "2", "--dry-run"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"sweep-array.sh", "merge.sh", "submit.sh", "scenario.toml", "slurm.json"})
    EXPECT_TRUE(fs::exists(job / f)) << f;
  EXPECT_TRUE(fs::is_directory(job / "logs"));
  EXPECT_FALSE(fs::exists(Calls())) << test::ReadBytes(Calls());
  EXPECT_EQ(test::ReadBytes(job / "scenario.toml"), test::ReadBytes(test::DataFile("small.toml")));
  EXPECT_NE(r.out.find("Dry run: nothing submitted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  merge=$(sbatch --parsable --dependency=afterok:${array%%;*} " +
                       (job / "merge.sh").string() + ")"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find((job / "merged").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Estimate per task: 3 samples on 4 threads"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("measured here, 6 flights"), std::string::npos) << r.out;
  // The binary and the scenario by absolute paths: a job runs in another folder.
  const std::string array = test::ReadBytes(job / "sweep-array.sh");
  EXPECT_NE(array.find("exec " + fs::canonical(kCli).string() + " sweep " +
                       (job / "scenario.toml").string()),
            std::string::npos)
      << array;
  EXPECT_NE(array.find("#SBATCH --array=0-3%2\n"), std::string::npos) << array;
}

TEST_F(SlurmCli, ASubmissionGivesTheArraysIdToTheMergesAfterok) {
  const fs::path job = tmp_ / "job";
  const Result r = Slurm(job, {"--shards", "3", "--flight-seconds", "2.5", "--no-plot"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::ReadBytes(Calls()), "--parsable " + (job / "sweep-array.sh").string() +
                                          "\n--parsable --dependency=afterok:101 " +
                                          (job / "merge.sh").string() + "\n");
  EXPECT_NE(r.out.find("Submitted the job array as job 101 and the merge as job 102"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("The merged results will be in " + (job / "merged").string()),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("scontrol update jobid=102 dependency=afterok:<its job id>,afterany:101"),
            std::string::npos)
      << r.out;
  // --flight-seconds replaces the measurement: 4 samples on 4 threads, 1 x 3 flights x 2.5 s.
  EXPECT_NE(r.out.find("x 2.5 s per flight = 7.5 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Cost per flight: given (--flight-seconds)"), std::string::npos) << r.out;

  // Again into the same folder (a resubmission): accepted, every task resumes its journal.
  fs::remove(Calls());
  const Result again = Slurm(job, {"--shards", "3", "--flight-seconds", "2.5", "--dry-run"});
  EXPECT_EQ(again.code, 0) << again.err;
  // With another shard count it would not resume: refused, the folder unchanged.
  const std::string before = test::ReadBytes(job / "sweep-array.sh");
  const Result other = Slurm(job, {"--shards", "4", "--dry-run"});
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("is the job folder of this sweep in --shards 3; --shards 4"),
            std::string::npos)
      << other.err;
  EXPECT_EQ(test::ReadBytes(job / "sweep-array.sh"), before);
}

struct BadSlurm {
  std::string what;
  std::vector<std::string> args;
  std::string message;
};

class SlurmCliRejects : public SlurmCli, public ::testing::WithParamInterface<BadSlurm> {};

TEST_P(SlurmCliRejects, WithExitCode2AClearMessageAndNothingWritten) {
  const fs::path job = tmp_ / "job";
  const BadSlurm& c = GetParam();
  const Result r = Slurm(job, c.args, c.what == "no sbatch on PATH" ? "none" : "stand-in");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(job));
  EXPECT_FALSE(fs::exists(Calls()));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SlurmCliRejects,
    ::testing::Values(
        BadSlurm{"no shards", {"--shards", "0"}, "--shards 0: must be in [1, 12]"},
        BadSlurm{"more shards than samples", {"--shards", "13"}, "--shards 13: must be in [1, 12]"},
        BadSlurm{"no running task",
                 {"--shards", "4", "--max-running", "0"},
                 "--max-running 0: must be in [1, N] = [1, 4]"},
        BadSlurm{"more running than tasks",
                 {"--shards", "4", "--max-running", "5"},
                 "--max-running 5: must be in [1, N] = [1, 4]"},
        BadSlurm{"no cpu",
                 {"--shards", "4", "--cpus-per-task", "0"},
                 "--cpus-per-task 0: must be in [1, 4096]"},
        BadSlurm{"a zero flight cost",
                 {"--shards", "4", "--flight-seconds", "0"},
                 "--flight-seconds 0: must be finite and > 0"},
        BadSlurm{"a negative flight cost",
                 {"--shards", "4", "--flight-seconds", "-1"},
                 "--flight-seconds -1: must be finite and > 0"},
        BadSlurm{"a bad override",
                 {"--shards", "4", "--set", "sweep.samples=0"},
                 "sweep.samples = 0: must be an integer in [1, 1000000]"},
        BadSlurm{"no sbatch on PATH", {"--shards", "4"}, "sbatch is not on PATH"}),
    [](const ::testing::TestParamInfo<BadSlurm>& p) { return test::TestName(p.param.what); });

TEST_F(SlurmCli, AFolderOfAnotherJobOrWithABlankInItsPathIsRefused) {
  fs::create_directories(tmp_ / "mine");
  test::WriteBytes(tmp_ / "mine" / "notes.txt", "keep");
  Result r = Slurm(tmp_ / "mine", {"--shards", "4", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not the job folder of a `quadsmc slurm`"), std::string::npos) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp_ / "mine"), fs::directory_iterator()), 1);
  r = Slurm(tmp_ / "my job", {"--shards", "4", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds ' '"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp_ / "my job"));
}

TEST_F(SlurmCli, MergeNamesTheShardsThatAreMissing) {
  const std::string small = test::DataFile("small.toml").string();
  const std::string path = "/usr/bin:/bin";
  for (const char* i : {"0", "1", "2"})
    ASSERT_EQ(Run({"--quiet", "sweep", small, "--shard", std::string(i) + "/3", "--out",
                   (tmp_ / ("shard-" + std::string(i))).string()},
                  path)
                  .code,
              0);
  // Shard 1 unfinished (its outputs gone, its journal kept), shard 2's folder absent.
  fs::remove(tmp_ / "shard-1" / "sweep.json");
  fs::remove_all(tmp_ / "shard-2");
  const std::vector<std::string> all = {(tmp_ / "shard-0").string(), (tmp_ / "shard-1").string(),
                                        (tmp_ / "shard-2").string()};
  std::vector<std::string> merge = {"merge"};
  merge.insert(merge.end(), all.begin(), all.end());
  merge.insert(merge.end(), {"--out", (tmp_ / "merged").string()});
  Result r = Run(merge, path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("2 of the 3 folders have no sweep.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(all[1] + " (shard 1/3 unfinished: its journal holds 4 of its 4 samples)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(all[2] + " (no such folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(all[0] + " ("), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp_ / "merged"));

  // Only the finished folder given: the shards no folder holds are named.
  r = Run({"merge", all[0], "--out", (tmp_ / "merged").string()}, path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("8 of 12 samples are in none of the folders (the first: sample 1); no "
                       "folder holds shard 1/3, 2/3"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(tmp_ / "merged"));
}

}  // namespace
}  // namespace quadsmc::sweep
