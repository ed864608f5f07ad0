// End-to-end: the robustness sweep (shortened) through the real `quadsmc` binary gives the same
// samples.csv, summary.json and sweep.json bytes for every --lanes value and thread count; a bad --lanes
// exits 2 and writes nothing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_helpers.hpp"

namespace quadsmc::sweep {
namespace {

namespace fs = std::filesystem;

class LanesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::kCli == nullptr) GTEST_SKIP() << "the quadsmc CLI is not built";
  }
  int Sweep(const std::string& out, const std::vector<std::string>& extra) {
    // 9 samples: a batch of 4 or 8 lanes is left part-full; 5 s flights with the disturbance
    // from 2 s, so every metric window is flown and CSMC diverges in some samples.
    std::vector<std::string> a = {"sweep",
                                  (fs::path(QUADSMC_SWEEP_TEST_DATA) / ".." / ".." / ".." /
                                   "scenarios" / "paper-robustness.toml")
                                      .string(),
                                  "--out",
                                  (tmp_ / out).string(),
                                  "--no-plot",
                                  "--quiet",
                                  "--set",
                                  "sweep.samples=9",
                                  "--set",
                                  "sweep.bootstrap=50",
                                  "--set",
                                  "simulation.duration=5"};
    for (int k = 0; k < 6; ++k)
      a.insert(a.end(),
               {"--set", "disturbance.components[" + std::to_string(k) + "].start_time=2"});
    a.insert(a.end(), extra.begin(), extra.end());
    return test::Wait(test::Spawn(test::kCli, a, tmp_ / (out + ".out"), tmp_ / (out + ".err")));
  }
  test::TempDir tmp_{"lanes-cli"};
};

TEST_F(LanesCli, EveryLaneCountAndThreadCountWritesTheSameBytes) {
  ASSERT_EQ(Sweep("alone", {"--lanes", "1", "--threads", "1"}), 0)
      << test::ReadBytes(tmp_ / "alone.err");
  const std::string samples = test::ReadBytes(tmp_ / "alone" / "samples.csv");
  const std::string summary = test::ReadBytes(tmp_ / "alone" / "summary.json");
  ASSERT_NE(samples.find("diverged"), std::string::npos) << "the test needs a diverged flight";
  for (const char* lanes : {"2", "4", "8", "auto"})
    for (const char* threads : {"1", "2"}) {
      const std::string out = std::string("lanes-") + lanes + "-threads-" + threads;
      ASSERT_EQ(Sweep(out, {"--lanes", lanes, "--threads", threads}), 0)
          << test::ReadBytes(tmp_ / (out + ".err"));
      EXPECT_EQ(test::ReadBytes(tmp_ / out / "samples.csv"), samples) << out;
      EXPECT_EQ(test::ReadBytes(tmp_ / out / "summary.json"), summary) << out;
      EXPECT_EQ(test::ReadBytes(tmp_ / out / "sweep.json"),
                test::ReadBytes(tmp_ / "alone" / "sweep.json"))
          << out;
    }
}

TEST_F(LanesCli, ALaneCountOutsideTheChoicesExitsTwoAndWritesNothing) {
  for (const char* bad : {"3", "0", "16", "wide", "-4"}) {
    const std::string out = std::string("bad-") + bad;
    EXPECT_EQ(Sweep(out, {"--lanes", bad}), 2) << bad;
    EXPECT_FALSE(fs::exists(tmp_ / out)) << bad;
    EXPECT_NE(test::ReadBytes(tmp_ / (out + ".err")).find("--lanes"), std::string::npos) << bad;
  }
}

}  // namespace
}  // namespace quadsmc::sweep
