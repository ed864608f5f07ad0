// End-to-end: the real `quadsmc` binary. A tuning killed with SIGKILL part-way and resumed writes
// the same tuned.toml, history.csv and tune.json as an uninterrupted one; bad [tune] input exits 2
// naming the key and writes nothing; tuned.toml is accepted by `quadsmc run` as it is.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "../sweep/test_helpers.hpp"
#include "tune_test_text.hpp"

namespace quadsmc::tune {
namespace {

namespace fs = std::filesystem;
using sweep::test::ReadBytes;

using sweep::test::kCli;
using sweep::test::Result;

class TuneCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kCli == nullptr) GTEST_SKIP() << "the quadsmc CLI is not built";
  }
  Result Run(const std::vector<std::string>& args) {
    const pid_t pid = sweep::test::Spawn(kCli, args, tmp_ / "stdout.txt", tmp_ / "stderr.txt");
    Result r{sweep::test::Wait(pid), "", ""};
    r.out = ReadBytes(tmp_ / "stdout.txt");
    r.err = ReadBytes(tmp_ / "stderr.txt");
    return r;
  }
  /// scenarios/tune-fair.toml with SOSMC alone and a 4 s flight (the disturbance from 2 s).
  std::vector<std::string> Tune(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {
        "tune",  std::string(QUADSMC_SOURCE_DIR) + "/scenarios/tune-fair.toml",
        "--out", (tmp_ / out).string(),
        "--set", "tune.controller=sosmc",
        "--set", "simulation.duration=4.0",
        "--set", "disturbance.onset=2.0",
        "--threads", "1", "--no-plot"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::size_t HistoryRows(const std::string& dir) {
    const std::string h = ReadBytes(tmp_ / dir / "sosmc/history.csv");
    const auto lines = static_cast<std::size_t>(std::count(h.begin(), h.end(), '\n'));
    return lines >= 1 ? lines - 1 : 0;
  }
  sweep::test::TempDir tmp_{"tune-cli"};
};

TEST_F(TuneCli, ATuningKilledWithSigkillAndResumedEqualsAnUninterruptedOne) {
  // The kill comes once 12 evaluations are in the history; should the tuning finish first, the
  // attempt is repeated with a larger budget (the test never passes without a real kill).
  std::uint64_t budget = 40;
  for (int attempt = 0;; ++attempt) {
    ASSERT_LT(attempt, 4) << "the tuning always finished before the kill";
    fs::remove_all(tmp_ / "killed");
    const std::vector<std::string> set = {"--set", "tune.budget=" + std::to_string(budget)};
    const pid_t pid = sweep::test::Spawn(kCli, Tune("killed", set), tmp_ / "k.out", tmp_ / "k.err");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
    bool ended = false;
    int status = 0;
    while (HistoryRows("killed") < 12 && std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        ended = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (ended) {
      budget *= 4;
      continue;
    }
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    ASSERT_EQ(sweep::test::Wait(pid), 128 + SIGKILL);
    ASSERT_FALSE(fs::exists(tmp_ / "killed/tune.json")) << "killed before the end";
    const Result resumed = Run(Tune("killed", set));
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    const Result whole = Run(Tune("whole", set));
    ASSERT_EQ(whole.code, 0) << whole.err;
    for (const char* f : {"tuned.toml", "tune.json", "sosmc/history.csv"})
      EXPECT_EQ(ReadBytes(tmp_ / "killed" / f), ReadBytes(tmp_ / "whole" / f)) << f;
    // tuned.toml flies as it is.
    const Result run = Run({"run", (tmp_ / "whole/tuned.toml").string(), "--no-plot", "--out",
                            (tmp_ / "tuned-run").string()});
    EXPECT_TRUE(run.code == 0 || run.code == 3) << run.err;  // 3: CSMC diverges, as in the paper
    EXPECT_TRUE(fs::exists(tmp_ / "tuned-run/metrics.json"));
    return;
  }
}

TEST_F(TuneCli, ABadLanesValueExitsTwoAndWritesNothingWithOrWithoutSlurm) {
  for (const char* bad : {"3", "0", "16", "four", ""}) {
    const Result r = Run(Tune("bad-lanes", {"--lanes", bad}));
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("--lanes"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected auto, 1, 2, 4 or 8"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp_ / "bad-lanes")) << "nothing written";
  }
  const Result s = Run(Tune("bad-lanes", {"--lanes", "3", "--slurm", (tmp_ / "job").string(),
                                          "--dry-run"}));
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_FALSE(fs::exists(tmp_ / "job")) << "no job folder";
}

TEST_F(TuneCli, EveryLanesValueWritesTheSameBytes) {
  // The robustness sweep with a robust [tune] table: a candidate's 5 samples in batches of 2
  // and 4 (the last part-full), or each alone.
  const fs::path file = tmp_ / "robust-tune.toml";
  sweep::test::WriteBytes(
      file, ReadBytes(fs::path(QUADSMC_SOURCE_DIR) / "scenarios/paper-robustness.toml") +
                test::TuneTable("samples = 5\n"));
  const auto with = [&](const std::string& out, const char* lanes) {
    return Run({"tune", file.string(), "--out", (tmp_ / out).string(), "--set",
                "simulation.duration=32.0", "--threads", "1", "--no-plot", "--lanes", lanes});
  };
  const Result alone = with("lanes-1", "1");
  ASSERT_EQ(alone.code, 0) << alone.err;
  for (const char* lanes : {"2", "4", "auto"}) {
    const std::string out = std::string("lanes-") + lanes;
    const Result r = with(out, lanes);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"tuned.toml", "tune.json", "sosmc/history.csv"})
      EXPECT_EQ(ReadBytes(tmp_ / out / f), ReadBytes(tmp_ / "lanes-1" / f)) << lanes << " " << f;
  }
}

struct Bad {
  std::string set, key;
};

class TuneCliBad : public TuneCli, public ::testing::WithParamInterface<Bad> {};

TEST_P(TuneCliBad, ExitsTwoNamingTheKeyAndWritesNothing) {
  const Result r = Run(Tune("bad", {"--set", GetParam().set}));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().key), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp_ / "bad")) << "nothing written";
}

INSTANTIATE_TEST_SUITE_P(
    Tune, TuneCliBad,
    ::testing::Values(Bad{"tune.budget=0", "tune.budget"},
                      Bad{"tune.gain[0].key=\"controllers.csmc.switching_gain.rol\"", "tune.gain[0].key"},
                      Bad{"tune.gain[0].min=10.0", "tune.gain[0].max"},
                      Bad{"tune.gain[2].min=-1.0", "tune.gain[2].min"},
                      Bad{"tune.objective[0].metric=\"after_disturbance.roll.rms\"", "tune.objective[0].metric"},
                      Bad{"tune.controller=\"sosmcc\"", "tune.controller"},
                      Bad{"tune.statistic=\"cvar\"", "tune.statistic"},
                      Bad{"tune.population=3", "tune.population"}),
    [](const auto& p) { return sweep::test::TestName(p.param.key + "_" + std::to_string(p.index)); });

}  // namespace
}  // namespace quadsmc::tune
