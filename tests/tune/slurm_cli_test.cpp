// End-to-end: `quadsmc tune FILE --slurm DIR` with a stand-in sbatch on PATH (it records its
// arguments and prints job ids as --parsable does): --dry-run writes the job and submits nothing,
// a submission runs `sbatch --parsable DIR/tune.sh`, a rerun into the job's own folder is
// accepted, bad input exits 2 and writes nothing. tests/cluster/slurm_test.sh runs a tuning on
// a live scheduler.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../sweep/test_helpers.hpp"
#include "tune_test_text.hpp"

namespace quadsmc::tune {
namespace {

namespace fs = std::filesystem;
using sweep::test::kCli;
using sweep::test::ReadBytes;
using sweep::test::Result;
using sweep::test::WriteBytes;

class TuneSlurmCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kCli == nullptr) GTEST_SKIP() << "the quadsmc CLI is not built";
    WriteBytes(File(), test::SmallTuneText());
    fs::create_directories(tmp_ / "bin");
    // The stand-in: one line of arguments per call; the n-th call prints the job id 100 + n.
    WriteBytes(tmp_ / "bin" / "sbatch",
               "#!/bin/bash\necho \"$*\" >> " + Calls().string() + "\necho \"$(( $(wc -l < " +
                   Calls().string() + ") + 100 ))\"\n");
    fs::permissions(tmp_ / "bin" / "sbatch", fs::perms::owner_all);
  }
  fs::path File() const { return tmp_ / "small-tune.toml"; }
  fs::path Calls() const { return tmp_ / "sbatch-calls.txt"; }
  /// Runs `quadsmc [before...] tune FILE args...`, with the stand-in sbatch on PATH or none.
  Result Tune(const std::vector<std::string>& args, bool sbatch = true,
              const std::string& file = "") {
    std::vector<std::string> a = {"tune", file.empty() ? File().string() : file};
    a.insert(a.end(), args.begin(), args.end());
    const std::string path =
        sbatch ? (tmp_ / "bin").string() + ":/usr/bin:/bin" : (tmp_ / "no-bin").string();
    const fs::path out = tmp_ / "stdout.txt", err = tmp_ / "stderr.txt";
    const int code = sweep::test::Wait(sweep::test::Spawn(kCli, a, out, err, path.c_str()));
    return {code, ReadBytes(out), ReadBytes(err)};
  }
  sweep::test::TempDir tmp_{"tune-slurm-cli"};
};

TEST_F(TuneSlurmCli, DryRunWritesTheJobAndSubmitsNothing) {
  const fs::path job = tmp_ / "job";
  const Result r = Tune({"--slurm", job.string(), "--dry-run", "--threads", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"tune.sh", "submit.sh", "scenario.toml", "slurm.json"})
    EXPECT_TRUE(fs::exists(job / f)) << f;
  EXPECT_TRUE(fs::is_directory(job / "logs"));
  EXPECT_FALSE(fs::exists(job / "tune")) << "the job writes it";
  EXPECT_FALSE(fs::exists(Calls()));
  EXPECT_EQ(ReadBytes(job / "scenario.toml"), test::SmallTuneText());
  EXPECT_NE(r.out.find("Dry run: nothing submitted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  job=$(sbatch --parsable " + (job / "tune.sh").string() + ")\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("The results will be in " + (job / "tune").string() +
                       "/{tuned.toml, tune.json, <controller>/history.csv}"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("measured here, 2 flights (the scenario itself flown 2 times"),
            std::string::npos)
      << r.out;
  const std::string script = ReadBytes(job / "tune.sh");
  EXPECT_NE(script.find("exec " + fs::canonical(kCli).string() + " tune " +
                        (job / "scenario.toml").string() +
                        " --threads \"${SLURM_CPUS_ON_NODE:-2}\" --out " +
                        (job / "tune").string() + "\n"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("#SBATCH --exclusive\n"), std::string::npos) << script;
}

TEST_F(TuneSlurmCli, ASubmissionRunsSbatchOnTheScriptAndARerunIsAccepted) {
  const fs::path job = tmp_ / "job";
  const Result r = Tune({"--slurm", job.string(), "--flight-seconds", "0.5", "--no-plot"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadBytes(Calls()), "--parsable " + (job / "tune.sh").string() + "\n");
  EXPECT_NE(r.out.find("Submitted the tuning as job 101."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sbatch --parsable " + (job / "tune.sh").string() +
                       " (it resumes from each controller's history.csv)"),
            std::string::npos)
      << r.out;
  // 10 evaluations + 2 comparisons, one at a time: 12 x 0.5 s.
  EXPECT_NE(r.out.find("12 flights on the busiest thread x 0.5 s per flight = 6 s"),
            std::string::npos)
      << r.out;
  EXPECT_NE(ReadBytes(job / "tune.sh").find(" --no-plot\n"), std::string::npos);

  // Into the same folder again (a resubmission): accepted. Another tuning: refused, unchanged.
  fs::remove(Calls());
  EXPECT_EQ(Tune({"--slurm", job.string(), "--flight-seconds", "0.5", "--dry-run"}).code, 0);
  const std::string before = ReadBytes(job / "tune.sh");
  const Result other =
      Tune({"--slurm", job.string(), "--flight-seconds", "0.5", "--set", "tune.seed=9"});
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("is the job folder of tuning "), std::string::npos) << other.err;
  EXPECT_EQ(ReadBytes(job / "tune.sh"), before);
  EXPECT_FALSE(fs::exists(Calls()));
}

struct BadTuneSlurm {
  std::string what;
  std::vector<std::string> args;  ///< after FILE; "JOB" is the job folder
  std::string message;
};

class TuneSlurmCliRejects : public TuneSlurmCli,
                            public ::testing::WithParamInterface<BadTuneSlurm> {};

TEST_P(TuneSlurmCliRejects, WithExitCode2AClearMessageAndNothingWritten) {
  const BadTuneSlurm& c = GetParam();
  const fs::path job = tmp_ / "job";
  std::vector<std::string> args = c.args;
  for (std::string& a : args)
    if (a == "JOB") a = job.string();
  const std::string file =
      c.what == "no tune table" ? sweep::test::DataFile("small.toml").string() : "";
  const Result r = Tune(args, c.what != "no sbatch on PATH", file);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(job));
  EXPECT_FALSE(fs::exists(tmp_ / "out"));
  EXPECT_FALSE(fs::exists(Calls()));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TuneSlurmCliRejects,
    ::testing::Values(
        BadTuneSlurm{"no thread", {"--slurm", "JOB", "--threads", "0"}, "--threads: Value 0 not in range 1 to 4096"},
        BadTuneSlurm{"a zero flight cost",
                     {"--slurm", "JOB", "--flight-seconds", "0"},
                     "tune: --flight-seconds 0: must be finite and > 0"},
        BadTuneSlurm{"a negative flight cost",
                     {"--slurm", "JOB", "--flight-seconds", "-1"},
                     "tune: --flight-seconds -1: must be finite and > 0"},
        BadTuneSlurm{"an output folder too",
                     {"--slurm", "JOB", "--out", "OUT"},
                     "tune: --out OUT: not with --slurm (the job writes its results to DIR/tune)"},
        BadTuneSlurm{"a dry run without slurm", {"--dry-run"}, "--dry-run requires --slurm"},
        BadTuneSlurm{"a flight cost without slurm",
                     {"--flight-seconds", "1"},
                     "--flight-seconds requires --slurm"},
        BadTuneSlurm{"a bad override",
                     {"--slurm", "JOB", "--set", "tune.budget=0"},
                     "tune.budget"},
        BadTuneSlurm{"no tune table", {"--slurm", "JOB"}, "tune: must be a table ([tune])"},
        BadTuneSlurm{"no sbatch on PATH", {"--slurm", "JOB"}, "sbatch is not on PATH"}),
    [](const ::testing::TestParamInfo<BadTuneSlurm>& p) {
      return sweep::test::TestName(p.param.what);
    });

TEST_F(TuneSlurmCli, AFolderOfSomethingElseOrWithABlankInItsPathIsRefused) {
  fs::create_directories(tmp_ / "mine");
  WriteBytes(tmp_ / "mine" / "notes.txt", "keep");
  Result r = Tune({"--slurm", (tmp_ / "mine").string(), "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not the job folder of a `quadsmc slurm` or `quadsmc tune --slurm`"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp_ / "mine"), fs::directory_iterator()), 1);
  r = Tune({"--slurm", (tmp_ / "my job").string(), "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds ' '"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp_ / "my job"));
}

}  // namespace
}  // namespace quadsmc::tune
