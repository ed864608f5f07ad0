// End-to-end: the real `quadsmc` binary. A sweep killed with SIGKILL part-way and resumed writes
// the same bytes as an uninterrupted one; shards merged by `quadsmc merge` equal one machine;
// invalid sweep specifications exit 2 with a clear message and write nothing.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <ostream>
#include <string>
#include <thread>
#include <vector>

#include "test_helpers.hpp"

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;

using test::kCli;
using test::Result;

pid_t Spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  return test::Spawn(kCli, args, out, err);
}
using test::Wait;


class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kCli == nullptr) GTEST_SKIP() << "the quadsmc CLI is not built (QUADSMC_BUILD_CLI=OFF)";
  }
  Result Run(std::vector<std::string> args) {
    const pid_t pid = Spawn(args, tmp_ / "stdout.txt", tmp_ / "stderr.txt");
    Result r{Wait(pid), "", ""};
    r.out = test::ReadBytes(tmp_ / "stdout.txt");
    r.err = test::ReadBytes(tmp_ / "stderr.txt");
    return r;
  }
  std::vector<std::string> Sweep(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {"sweep", test::DataFile("small.toml").string(), "--out",
                                  (tmp_ / out).string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  void ExpectSameOutputs(const std::string& a, const std::string& b) {
    for (const char* f : {"samples.csv", "summary.json", "sweep.json"}) {
      ASSERT_TRUE(fs::exists(tmp_ / a / f)) << a << "/" << f;
      EXPECT_EQ(test::ReadBytes(tmp_ / a / f), test::ReadBytes(tmp_ / b / f)) << f;
    }
  }
  std::size_t JournalRows(const std::string& dir) {
    const std::string j = test::ReadBytes(tmp_ / dir / "journal.csv");
    const auto lines = static_cast<std::size_t>(std::count(j.begin(), j.end(), '\n'));
    return lines >= 2 ? lines - 2 : 0;
  }
  test::TempDir tmp_{"cli"};
};

TEST_F(Cli, ASweepKilledWithSigkillAndResumedEqualsAnUninterruptedOne) {
  // One thread, 2 s flights: the kill comes once 20 samples are in the journal, so the process
  // dies part-way with samples still to fly. Should a fast machine finish first, the attempt is
  // repeated with 4x the samples (the test never passes without a real kill part-way).
  std::uint64_t samples = 100;
  std::vector<std::string> more;
  for (int attempt = 0;; ++attempt) {
    ASSERT_LT(attempt, 4) << "the sweep always finished before the kill";
    fs::remove_all(tmp_ / "killed");
    more = {"--set", "sweep.samples=" + std::to_string(samples),
            "--set", "simulation.duration=2.0",
            "--set", "disturbance.onset=1.0"};
    std::vector<std::string> one = more;
    one.insert(one.end(), {"--threads", "1"});
    const pid_t pid = Spawn(Sweep("killed", one), tmp_ / "k.out", tmp_ / "k.err");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int status = 0;
    bool ended = false;
    while (JournalRows("killed") < 20 && std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        ended = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (ended) {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << test::ReadBytes(tmp_ / "k.err");
      samples *= 4;
      continue;
    }
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    const int code = Wait(pid);
    if (code == 0) {  // it finished between the last poll and the kill
      samples *= 4;
      continue;
    }
    ASSERT_EQ(code, 128 + SIGKILL);
    break;
  }
  const std::size_t rows = JournalRows("killed");
  EXPECT_GE(rows, 20u);
  EXPECT_LT(rows, samples);
  EXPECT_FALSE(fs::exists(tmp_ / "killed" / "samples.csv")) << "no output of a killed sweep";
  EXPECT_FALSE(fs::exists(tmp_ / "killed" / "summary.json"));

  // The same command resumes (on two threads: the thread count does not matter) ...
  std::vector<std::string> two = more;
  two.insert(two.end(), {"--threads", "2"});
  const Result r = Run(Sweep("killed", two));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("resumed from the journal"), std::string::npos) << r.out;
  // ... and ends with exactly the files of a run that was never interrupted.
  const Result u = Run(Sweep("uninterrupted", two));
  ASSERT_EQ(u.code, 0) << u.err;
  ExpectSameOutputs("killed", "uninterrupted");
}

TEST_F(Cli, ThreadsAndShardsMergedGiveTheSameBytes) {
  ASSERT_EQ(Run(Sweep("one", {"--threads", "1"})).code, 0);
  ASSERT_EQ(Run(Sweep("two", {"--threads", "2"})).code, 0);
  ExpectSameOutputs("one", "two");
  for (const char* s : {"0/3", "1/3", "2/3"}) {
    const std::string dir = std::string("s") + s[0];
    const Result r = Run(Sweep(dir, {"--shard", s, "--threads", "2"}));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const Result m = Run({"merge", (tmp_ / "s2").string(), (tmp_ / "s0").string(),
                        (tmp_ / "s1").string(), "--out", (tmp_ / "merged").string()});
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.out.find("Merged 3 folders (12 samples)"), std::string::npos) << m.out;
  ExpectSameOutputs("merged", "one");
  // The terminal table reports completion and paired win rates.
  const Result t = Run(Sweep("one", {"--threads", "2"}));
  EXPECT_NE(t.out.find("completed"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("Paired win rates"), std::string::npos) << t.out;
  const Result j = Run(
      {"--json", "sweep", test::DataFile("small.toml").string(), "--out", (tmp_ / "one").string()});
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_EQ(j.out, test::ReadBytes(tmp_ / "one" / "summary.json"));
}

struct BadCli {
  const char* what;
  std::vector<std::string> extra;
  std::string message_part;
};
void PrintTo(const BadCli& c, std::ostream* os) { *os << c.what; }

class CliRejects : public Cli, public ::testing::WithParamInterface<BadCli> {};

TEST_P(CliRejects, WithExitCode2AClearMessageAndNoOutput) {
  const BadCli& c = GetParam();
  const Result r = Run(Sweep("bad", c.extra));
  EXPECT_EQ(r.code, 2) << c.what << "\n" << r.err;
  EXPECT_NE(r.err.find(c.message_part), std::string::npos)
      << c.what << ": stderr lacks '" << c.message_part << "':\n"
      << r.err;
  EXPECT_FALSE(fs::exists(tmp_ / "bad")) << c.what << ": an output folder was created";
}

INSTANTIATE_TEST_SUITE_P(
    Sweep, CliRejects,
    ::testing::Values(
        BadCli{"unknown scenario key",
               {"--set", "sweep.vary[0].key=\"plant.mas\""},
               "sweep.vary[0].key = \"plant.mas\""},
        BadCli{"unknown sweep key", {"--set", "sweep.seeds=3"}, "sweep.seeds = 3"},
        BadCli{"empty range",
               {"--set", "sweep.vary[4].max=-0.3"},
               "sweep.vary[4].max = -0.3: must be > min (-0.3); the range is empty"},
        BadCli{"negative std dev",
               {"--set", "sweep.vary[3].std_dev=-0.2"},
               "sweep.vary[3].std_dev = -0.2: must be finite and > 0"},
        BadCli{"more samples than the limit",
               {"--set", "sweep.samples=2000000"},
               "sweep.samples = 2000000: must be an integer in [1, 1000000] (at most 1000000 "
               "samples per sweep)"},
        BadCli{"a bad shard", {"--shard", "3/3"}, "--shard 3/3: i = 3, must be in [0, N - 1]"},
        BadCli{"a malformed shard", {"--shard", "half"}, "expected i/N"}),
    [](const ::testing::TestParamInfo<BadCli>& p) { return test::TestName(p.param.what); });

TEST_F(Cli, AScenarioWithoutASweepTableOrAMissingFileExits2) {
  const fs::path paper =
      fs::path(QUADSMC_SWEEP_TEST_DATA) / ".." / ".." / ".." / "scenarios" / "paper.toml";
  Result r = Run({"sweep", paper.string(), "--out", (tmp_ / "x").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sweep = (missing): must be a [sweep] table"), std::string::npos) << r.err;
  r = Run({"sweep", (tmp_ / "nope.toml").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  r = Run({"merge", (tmp_ / "nowhere").string(), "--out", (tmp_ / "m").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("has no sweep.json"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace quadsmc::sweep
