// The tuner on the paper's flight (shortened): never worse than the start, the same bytes for
// every thread count and after a resume, foreign folders refused, the [tune] table's errors,
// the cost levels, the robust statistics' order, and constraints that agree with the stability
// analysis.
#include "quadsmc/tune/tuner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "../sweep/test_helpers.hpp"
#include "tune_test_text.hpp"
#include "quadsmc/simulation/lanes.hpp"
#include "quadsmc/simulation/registry.hpp"
#include "quadsmc/stability/stability_analysis.hpp"

namespace quadsmc::tune {
namespace {

using sweep::test::ReadBytes;
using sweep::test::TempDir;
using sweep::test::WriteBytes;

std::string PaperText() { return ReadBytes(std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios/paper.toml"); }

// 4 s of flight with the disturbance from 2 s: cheap under the sanitizers.
const std::vector<std::string> kShort = {"simulation.duration=4.0", "disturbance.onset=2.0"};

TunePlan Plan(const std::string& extra = "", std::vector<std::string> overrides = kShort) {
  return PlanTune(PaperText() + test::TuneTable(extra), "paper-tune.toml", overrides);
}

TEST(Tuner, TheTunedCostIsNeverWorseThanTheStartAndTunedTomlFliesTheBestGains) {
  const TunePlan plan = Plan();
  ASSERT_EQ(plan.spec.controllers, std::vector<std::string>{"sosmc"});
  TempDir dir("tune-best");
  TuneOptions o;
  o.out = dir / "out";
  o.threads = 2;
  const TuneOutcome r = RunTune(plan, o);
  ASSERT_TRUE(r.finished);
  const ControllerTuning& t = r.controllers.front();
  EXPECT_EQ(t.history.size(), 10u);
  EXPECT_EQ(t.history.front().gains, (std::vector<double>{0.4, 0.4})) << "the scenario's gains first";
  for (const Evaluation& e : t.history) EXPECT_GE(e.cost, t.history[t.best].cost);
  EXPECT_LE(t.history[t.best].cost, t.history.front().cost);
  // The comparison flights fly the scenario itself: their cost is the history's for those gains.
  EXPECT_EQ(t.before.cost, t.history.front().cost);
  EXPECT_EQ(t.after.cost, t.history[t.best].cost);
  // tuned.toml is a scenario quadsmc run accepts, holding the best gains.
  const scenario::Scenario tuned =
      scenario::ScenarioFromTable(scenario::ParseScenarioText(r.tuned_toml, "tuned.toml"), "tuned.toml");
  bool found = false;
  for (const AnyControllerConfig& c : tuned.controllers)
    if (ControllerName(c) == "sosmc") {
      const auto& smc = std::get<ControllerConfig>(c);
      EXPECT_EQ(smc.gamma[kRoll], t.history[t.best].gains[0]);
      EXPECT_EQ(smc.gamma[kPitch], t.history[t.best].gains[1]);
      found = true;
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(ReadBytes(o.out / "tuned.toml"), r.tuned_toml);
}

TEST(Tuner, OneAndTwoThreadsWriteTheSameBytes) {
  // Two controllers: with two threads they are tuned side by side.
  const TunePlan plan = Plan(
      "[[tune.gain]]\nkey = \"controllers.asosmc.gamma.roll\"\nmin = 0.01\nmax = 10.0\n"
      "scale = \"log\"\n");
  ASSERT_EQ(plan.spec.controllers, (std::vector<std::string>{"sosmc", "asosmc"}));
  TempDir dir("tune-threads");
  for (unsigned threads : {1u, 2u}) {
    TuneOptions o;
    o.out = dir / ("t" + std::to_string(threads));
    o.threads = threads;
    RunTune(plan, o);
  }
  for (const char* f :
       {"tuned.toml", "tune.json", "sosmc/history.csv", "asosmc/history.csv", "tune-setup.json"})
    EXPECT_EQ(ReadBytes(dir / "t1" / f), ReadBytes(dir / "t2" / f)) << f;
}

TEST(Tuner, AResumedTuningEndsWithTheSameBytesAsAnUninterruptedOne) {
  const TunePlan plan = Plan();
  TempDir dir("tune-resume");
  TuneOptions whole;
  whole.out = dir / "whole";
  RunTune(plan, whole);

  TuneOptions part;
  part.out = dir / "part";
  part.stop_after = 6;
  EXPECT_FALSE(RunTune(plan, part).finished);
  EXPECT_FALSE(std::filesystem::exists(part.out / "tune.json")) << "no outputs when interrupted";
  // A line torn by a kill in the middle of its write: dropped and flown again.
  std::ofstream(part.out / "sosmc/history.csv", std::ios::app) << "6,flown,0.12";
  part.stop_after = 0;
  const TuneOutcome r = RunTune(plan, part);
  EXPECT_EQ(r.controllers.front().resumed, 6u);
  for (const char* f : {"tuned.toml", "tune.json", "sosmc/history.csv"})
    EXPECT_EQ(ReadBytes(whole.out / f), ReadBytes(part.out / f)) << f;
}

TEST(Tuner, RefusesAFolderOfAnotherTuningOrOfAnythingElse) {
  TempDir dir("tune-foreign");
  TuneOptions o;
  o.out = dir / "a";
  o.stop_after = 1;
  RunTune(Plan(), o);
  o.stop_after = 0;
  EXPECT_THROW(RunTune(Plan("", {"simulation.duration=4.0", "tune.seed=4"}), o), TuneUsageError);
  WriteBytes(dir / "b.txt", "x");
  o.out = dir.path();
  EXPECT_THROW(RunTune(Plan(), o), TuneUsageError);
}

struct BadTune {
  std::string what, extra, key;
};

class BadTuneTable : public ::testing::TestWithParam<BadTune> {};

TEST_P(BadTuneTable, IsRejectedNamingTheKey) {
  const BadTune& b = GetParam();
  try {
    (void)PlanTune(PaperText() + b.extra, "bad.toml", kShort);
    FAIL() << b.what << ": accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.key_path(), b.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(b.key), std::string::npos) << e.what();
  }
}

const std::string kGain = "[[tune.objective]]\nmetric = \"whole.roll.rmse\"\n[[tune.gain]]\n";

INSTANTIATE_TEST_SUITE_P(
    Tune, BadTuneTable,
    ::testing::Values(
        BadTune{"pso with one particle", "[tune]\nalgorithm = \"pso\"\npopulation = 1\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.population"},
        BadTune{"cmaes with four individuals", "[tune]\npopulation = 4\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.population"},
        BadTune{"unknown gain", "[tune]\n" + kGain + "key = \"controllers.sosmc.gama.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.gain[0].key"},
        BadTune{"unknown controller", "[tune]\n" + kGain + "key = \"controllers.pid.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.gain[0].key"},
        BadTune{"bounds reversed", "[tune]\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 1.0\nmax = 0.1\n", "tune.gain[0].max"},
        BadTune{"bound outside the gain's range", "[tune]\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = -1.0\nmax = 1.0\n", "tune.gain[0].min"},
        BadTune{"log scale through zero", "[tune]\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.0\nmax = 1.0\nscale = \"log\"\n", "tune.gain[0].min"},
        BadTune{"start outside the bounds", "[tune]\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 1.0\nmax = 2.0\n", "tune.gain[0].key"},
        BadTune{"budget 0", "[tune]\nbudget = 0\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.budget"},
        BadTune{"budget below two generations", "[tune]\nbudget = 9\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.budget"},
        BadTune{"unknown metric", "[tune]\n[[tune.objective]]\nmetric = \"whole.roll.rmsd\"\n[[tune.gain]]\nkey = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.objective[0].metric"},
        BadTune{"unknown algorithm", "[tune]\nalgorithm = \"cma\"\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.algorithm"},
        BadTune{"samples without a sweep", "[tune]\nsamples = 4\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.samples"},
        BadTune{"no gains", "[tune]\n[[tune.objective]]\nmetric = \"whole.roll.rmse\"\n", "tune.gain"},
        BadTune{"constraint on a first-order law", "[tune]\nconstraints = [\"super_twisting_robustness\"]\n" + kGain + "key = \"controllers.csmc.switching_gain.roll\"\nmin = 0.0001\nmax = 1.0\n", "tune.constraints"},
        BadTune{"bound without its constraint", "[tune]\nmax_reaching_time = 3.0\n" + kGain + "key = \"controllers.sosmc.gamma.roll\"\nmin = 0.1\nmax = 1.0\n", "tune.max_reaching_time"}),
    [](const auto& p) { return sweep::test::TestName(p.param.what); });

TEST(Tuner, CostLevelsPutEveryDivergenceAboveEveryCompletedFlight) {
  const TunePlan plan = Plan("penalty = 100.0\n");
  sweep::RunOutcome done;
  done.metrics.assign(plan.metrics.names.size(), 0.0);
  done.metrics[plan.spec.objective[0].column] = 3.0;
  done.metrics[plan.spec.objective[1].column] = 4.0;
  EXPECT_EQ(FlightCost(plan, done, 4.0), 7.0);
  done.metrics[plan.spec.objective[0].column] = 1e9;
  EXPECT_EQ(FlightCost(plan, done, 4.0), 100.0) << "cut to the penalty";
  sweep::RunOutcome late, early;
  late.status = early.status = RunStatus::kDiverged;
  late.end_time = 3.9;
  early.end_time = 0.1;
  EXPECT_GT(FlightCost(plan, late, 4.0), 100.0);
  EXPECT_GT(FlightCost(plan, early, 4.0), FlightCost(plan, late, 4.0)) << "earlier costs more";
  EXPECT_LE(FlightCost(plan, early, 4.0), 200.0);
}

TEST(Tuner, TheRobustStatisticsAreOrderedAsTheyMustBe) {
  // The paper's robustness sweep: a perturbed plant per sample.
  const std::string text =
      ReadBytes(std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios/paper-robustness.toml") +
      test::TuneTable("samples = 4\nlevel = 0.5\n");
  const std::vector<double> gains = {0.4, 0.4};
  std::map<std::string, double> cost;
  for (const char* stat : {"mean", "quantile", "cvar"}) {
    // Its disturbance components start at 30 s, and its [sweep] compares after-onset metrics.
    std::vector<std::string> o = {"simulation.duration=32.0"};
    o.push_back(std::string("tune.statistic=") + stat);
    const TunePlan plan = PlanTune(text, "robust.toml", o);
    cost[stat] = EvaluateCandidates(plan, "sosmc", {gains}, 2).front().cost;
  }
  // CVaR at 0.5 is the mean of the worst half: at least the median and at least the mean.
  EXPECT_GE(cost["cvar"], cost["quantile"]);
  EXPECT_GE(cost["cvar"], cost["mean"]);
  EXPECT_GT(cost["mean"], 0.0);
}

TEST(Tuner, ACandidatesSamplesInLanesGiveTheSameEvaluationsBitForBit) {
  // Six samples of the robustness sweep per candidate: batches of 2 and 4 lanes, a last batch
  // that is not full, against each flight alone.
  const std::string text =
      ReadBytes(std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios/paper-robustness.toml") +
      test::TuneTable("samples = 6\n");
  const TunePlan plan = PlanTune(text, "robust.toml", {"simulation.duration=32.0"});
  const std::vector<std::vector<double>> candidates = {{0.4, 0.4}, {1.5, 0.2}, {8.0, 8.0}};
  // The samples may share lanes (else this test would compare flights alone with themselves).
  ASSERT_TRUE(plan.sweep.has_value());
  std::vector<scenario::Scenario> samples;
  for (std::uint64_t k = 0; k < 2; ++k) {
    toml::table t = plan.effective;
    for (const sweep::Assignment& a : sweep::DrawSample(*plan.sweep, k))
      scenario::ApplyOverride(t, a.key, a.toml_text);
    samples.push_back(scenario::ScenarioFromTable(t, "robust.toml"));
  }
  EXPECT_EQ(LaneIneligibility(samples[0].simulation, samples[0].controllers[1]), "");
  EXPECT_EQ(LaneMismatch(samples[0].simulation, samples[1].simulation), "");
  EXPECT_NE(samples[0].simulation.plant, samples[1].simulation.plant) << "a perturbed plant each";
  const std::vector<Evaluation> alone = EvaluateCandidates(plan, "sosmc", candidates, 2, 1);
  ASSERT_EQ(alone.size(), candidates.size());
  // Some of a candidate's flights diverge (a masked lane) and some complete (metrics in lanes).
  for (const Evaluation& e : alone) {
    EXPECT_GT(e.diverged, 0u);
    EXPECT_LT(e.diverged, 6u);
  }
  for (int lanes : {2, 4, 0}) {
    const std::vector<Evaluation> batched = EvaluateCandidates(plan, "sosmc", candidates, 1, lanes);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      EXPECT_EQ(std::memcmp(&batched[c].cost, &alone[c].cost, sizeof(double)), 0)
          << "lanes " << lanes << " candidate " << c << ": " << batched[c].cost << " vs "
          << alone[c].cost;
      EXPECT_EQ(batched[c].status, alone[c].status);
      EXPECT_EQ(batched[c].diverged, alone[c].diverged);
      EXPECT_EQ(batched[c].reason, alone[c].reason);
    }
  }
}

TEST(Tuner, ConstraintsRejectWhatTheStabilityAnalysisRejects) {
  // SOSMC's roll channel: alpha (K21) and gamma (K22), judged on roll alone.
  const std::string table = R"(
[tune]
budget = 12
constraints = ["super_twisting_robustness", "lyapunov_positive_definite"]
constraint_axes = ["roll"]
[[tune.gain]]
key = "controllers.sosmc.alpha.roll"
min = 0.0001
max = 10.0
[[tune.gain]]
key = "controllers.sosmc.gamma.roll"
min = 0.01
max = 100.0
[[tune.objective]]
metric = "whole.roll.rmse"
)";
  const TunePlan plan = PlanTune(PaperText() + table, "constrained.toml", kShort);
  // Moreno-Osorio's sufficient condition needs gamma well above L = 0.785 for a small alpha.
  const std::vector<std::vector<double>> candidates = {
      {0.001, 0.4}, {1.0, 2.0}, {2.0, 5.0}, {3.0, 10.0}};
  const std::vector<Evaluation> evals = EvaluateCandidates(plan, "sosmc", candidates, 1);
  int rejected = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    std::vector<std::string> o = kShort;
    o.push_back("controllers.sosmc.alpha.roll=" + sweep::TomlFloatText(candidates[i][0]));
    o.push_back("controllers.sosmc.gamma.roll=" + sweep::TomlFloatText(candidates[i][1]));
    const scenario::Scenario s = scenario::LoadScenario(
        std::filesystem::path(QUADSMC_SOURCE_DIR) / "scenarios/paper.toml", o);
    // The report `quadsmc stability` prints (its reduced-system runs left out: they change no
    // condition, and take seconds).
    stability::StabilityOptions so;
    so.run_closed_loop = false;
    so.simulate_reduced = false;
    const auto report = stability::AnalyzeStability(s.simulation, {s.controllers[1]}, so);
    bool met = true;
    for (const auto& ch : report.controllers.front().channels) {
      if (ch.axis != kRoll) continue;
      for (const auto& p : ch.points)
        met = met && p.robustness.sufficient_met && p.lyapunov.p_positive_definite;
    }
    EXPECT_EQ(evals[i].status == EvaluationStatus::kRejected, !met)
        << "alpha " << candidates[i][0] << ", gamma " << candidates[i][1];
    if (!met) {
      EXPECT_EQ(evals[i].reason, "super_twisting_robustness");
    }
    rejected += !met;
  }
  EXPECT_EQ(rejected, 2) << "(0.001, 0.4) and (1, 2) fail the condition, (2, 5) and (3, 10) meet it";
}

}  // namespace
}  // namespace quadsmc::tune
