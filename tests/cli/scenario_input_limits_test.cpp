// Inputs at the edges of the scenario format: files too large to read, errors of values given by
// --set (named by their argument, with the nearest key), and rules between two keys (reported
// against the key the user wrote, with its value).
#include <chrono>
#include <regex>

#include "cli_test_helpers.hpp"
#include "quadsmc/scenario/scenario.hpp"

namespace quadsmc::clitest {
namespace {

namespace sc = quadsmc::scenario;

// ---------------------------------------------------------------- file size

TEST(ScenarioFileSize, AHugeFileIsRefusedByItsSizeBeforeItIsRead) {
  // 16 GiB, sparse: reading it whole would take minutes and more memory than the test machine
  // has, so only a refusal by size can pass.
  const fs::path d = FreshDir("huge_scenario");
  const fs::path f = d / "huge.toml";
  { std::ofstream(f) << "name = \"t\"\n"; }
  fs::resize_file(f, std::uintmax_t{16} << 30);
  const auto start = std::chrono::steady_clock::now();
  try {
    sc::ReadScenarioFile(f);
    FAIL() << "a 16 GiB scenario was accepted";
  } catch (const sc::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("the file is 17179869184 bytes"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("limited to 1048576 bytes"), std::string::npos);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  fs::remove(f);
}

TEST(ScenarioFileSize, AStreamWithoutASizeIsReadOnlyUpToTheLimit) {
  // /dev/zero never ends: the reader stops one byte past the limit.
  if (!fs::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  try {
    sc::ReadScenarioFile("/dev/zero");
    FAIL() << "/dev/zero was accepted";
  } catch (const sc::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1048576 bytes"), std::string::npos) << e.what();
  }
}

TEST(ScenarioFileSize, FiftyMegabytesExitTwoThroughTheCli) {
  const fs::path d = FreshDir("big_scenario");
  { std::ofstream(d / "big.toml") << "name = \"t\"\n"; }
  fs::resize_file(d / "big.toml", std::uintmax_t{50} << 20);
  const CommandResult r = RunCli({"check", "big.toml"}, d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("big.toml: error: the file is 52428800 bytes"), std::string::npos) << r.err;
}

// ---------------------------------------------------------------- --set

struct SetCase {
  const char* name;
  std::string assignment;
  std::vector<std::string> expect;  // substrings of the message
};

void PrintTo(const SetCase& c, std::ostream* os) { *os << c.name; }

class SetError : public ::testing::TestWithParam<SetCase> {};

TEST_P(SetError, NamesTheSetArgumentNotTheFileAndTheNearestKey) {
  const SetCase& c = GetParam();
  const fs::path d = FreshDir(std::string("set_error_") + c.name);
  const CommandResult r =
      RunCli({"check", Source("scenarios/paper.toml").string(), "--set", c.assignment}, d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("quadsmc: (--set " + c.assignment + "): error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("paper.toml"), std::string::npos) << "blames the file: " << r.err;
  for (const std::string& s : c.expect)
    EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    Overrides, SetError,
    ::testing::Values(
        // A table the file does not have: created by --set, so the error is the argument's.
        SetCase{"unknown_table", "foo.bar=1", {"error: foo: unknown key", "allowed here: "}},
        SetCase{"misspelt_table",
                "simulaton.duration=1",
                {"simulaton: unknown key", "did you mean 'simulation'"}},
        SetCase{"misspelt_key_in_new_table",
                "limits.max_positon=50",
                {"limits.max_positon: unknown key", "did you mean 'limits.max_position'"}},
        // An index or a sub-key of a key that takes one value.
        SetCase{"index_of_a_number",
                "vehicle.mass[0]=0.1",
                {"vehicle.mass[0]: vehicle.mass takes a single value (a number, in [1e-06, "
                 "1e+06]), not an array",
                 "did you mean 'vehicle.mass'"}},
        SetCase{"subkey_of_a_number",
                "limits.max_position.x=50",
                {"limits.max_position.x: limits.max_position takes a single value", "not a table",
                 "did you mean 'limits.max_position'"}},
        // A number the file writes: the override itself says what it is.
        SetCase{"subkey_of_a_number_in_the_file",
                "simulation.step.x=0.1",
                {"simulation.step.x: 'simulation.step' is a float, it has no key 'x'"}},
        SetCase{
            "index_of_a_choice",
            "model.mixer.pattern[1]=\"custom\"",
            {"model.mixer.pattern[1]: model.mixer.pattern takes a single value", "\"spec-plus\""}}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

// ---------------------------------------------------------------- rules between keys

struct PairCase {
  const char* name;
  const char* toml;                 // the [simulation] table's body
  std::vector<std::string> expect;  // substrings; the first one is "LINE:COLUMN: error: KEY = "
};

void PrintTo(const PairCase& c, std::ostream* os) { *os << c.name; }

class KeyPairRule : public ::testing::TestWithParam<PairCase> {};

TEST_P(KeyPairRule, PointsAtTheKeyTheFileWritesAndQuotesItsValue) {
  const PairCase& c = GetParam();
  const fs::path d = FreshDir(std::string("pair_") + c.name);
  WriteText(d / "bad.toml", std::string("[simulation]\n") + c.toml);
  const CommandResult r = RunCli({"check", "bad.toml"}, d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const std::string& s : c.expect)
    EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in: " << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Simulation, KeyPairRule,
    ::testing::Values(
        PairCase{"duration_beyond_a_billion_steps",
                 "duration = 1e12\n",
                 {"bad.toml:2:12: error: simulation.duration = 1e+12: must be at most 1e9 x "
                  "simulation.step = 5e+06 (at most 1e9 steps of simulation.step = 0.005)"}},
        PairCase{"step_below_a_billionth_of_the_duration",
                 "step = 1e-9\n",
                 {"bad.toml:2:8: error: simulation.step = 1e-09: must be at least "
                  "simulation.duration / 1e9 = 6e-08"}},
        PairCase{"duration_not_a_whole_number_of_steps",
                 "duration = 60.001\n",
                 {"bad.toml:2:12: error: simulation.duration = 60.001: must be a whole multiple "
                  "of simulation.step (0.005)"}},
        PairCase{"duration_shorter_than_one_step",
                 "duration = 1e-300\n",
                 {"bad.toml:2:12: error: simulation.duration = 1e-300: must be a whole multiple "
                  "of simulation.step (0.005)"}},
        PairCase{"step_not_dividing_the_control_period",
                 "step = 0.003\n",
                 {"bad.toml:2:8: error: simulation.step = 0.003: must be a whole divisor of "
                  "simulation.control_period (0.005)"}},
        // Both written: the step, as before (the first of the pair).
        PairCase{"both_written",
                 "step = 0.007\nduration = 60\n",
                 {"bad.toml:2:8: error: simulation.step = 0.007: must be a whole divisor of "
                  "simulation.duration (60)"}}),
    [](const auto& test_info) { return std::string(test_info.param.name); });

}  // namespace
}  // namespace quadsmc::clitest
