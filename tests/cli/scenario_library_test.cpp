// The scenario library (quadsmc::scenario) on its own: pre-scan, overrides, round trip.
#include <gtest/gtest.h>

#include "cli_test_helpers.hpp"
#include "quadsmc/scenario/names.hpp"
#include "quadsmc/scenario/scenario.hpp"

namespace quadsmc::scenario {
namespace {

// The sliding-mode configuration of a scenario's controller (these scenarios have no other kind).
const ControllerConfig& Smc(const AnyControllerConfig& c) { return std::get<ControllerConfig>(c); }

toml::table Parse(const std::string& text) { return ParseScenarioText(text, "t.toml"); }

Scenario FromText(const std::string& text, const std::vector<std::string>& sets = {}) {
  toml::table t = Parse(text);
  for (const std::string& s : sets) ApplyOverrideAssignment(t, s);
  return ScenarioFromTable(t, "t.toml");
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioDefaults, EmptyFileIsThePaperExperiment) {
  const Scenario s = FromText("");
  EXPECT_EQ(s.name, "t");  // the file's stem
  ASSERT_EQ(s.controllers.size(), 3u);
  EXPECT_EQ(Smc(s.controllers[0]).law, ReachingLaw::kCsmc);
  EXPECT_EQ(Smc(s.controllers[2]).law, ReachingLaw::kAsosmc);
  // docs/model.md §9 Table 1 and Table 2, §11 solver.
  EXPECT_EQ(s.simulation.nominal.mass, 0.0627);
  EXPECT_EQ(s.simulation.plant.mass, 0.0627);
  EXPECT_EQ(s.simulation.step, 0.005);
  EXPECT_EQ(s.simulation.duration, 60.0);
  EXPECT_EQ(Smc(s.controllers[2]).beta[2], 12.0);   // K33
  EXPECT_EQ(Smc(s.controllers[2]).gamma[2], 15.0);  // K32
  EXPECT_EQ(s.simulation.disturbance.OnsetTime(), 30.0);
  EXPECT_EQ(s.OutputDirectory(), std::filesystem::path("out/t"));
}

TEST(ScenarioPlant, PlantTableOverridesThePlantOnly) {
  const Scenario s = FromText("[vehicle]\nmass = 0.07\n[plant]\ninertia_x = 6e-5\n");
  EXPECT_EQ(s.simulation.nominal.mass, 0.07);
  EXPECT_EQ(s.simulation.plant.mass, 0.07);  // [plant] starts from [vehicle]
  EXPECT_EQ(s.simulation.nominal.inertia_x, 0.0569e-3);
  EXPECT_EQ(s.simulation.plant.inertia_x, 6e-5);
  const Scenario m =
      FromText("[vehicle]\npreset = \"paper\"\n[plant]\npreset = \"simulink-mambo\"\n");
  EXPECT_EQ(m.simulation.nominal.gravity, 9.8);
  EXPECT_EQ(m.simulation.plant.gravity, 9.81);
}

TEST(ScenarioControllers, YawDragFollowsTheModelUnlessGiven) {
  // docs/model.md §13 item 4: plant and controller must use the same form by default.
  const Scenario s = FromText(
      "[model]\nyaw_drag = \"with-arm\"\n[[controllers]]\npreset = \"asosmc\"\n"
      "[[controllers]]\nname = \"mismatch\"\npreset = \"asosmc\"\n"
      "yaw_drag = \"control-law\"\n");
  EXPECT_EQ(Smc(s.controllers[0]).yaw_drag, YawDragForm::kWithArm);
  EXPECT_EQ(Smc(s.controllers[1]).yaw_drag, YawDragForm::kControlLaw);
}

TEST(ScenarioOverrides, SetExistingCreatedAndIndexedKeys) {
  const std::string text =
      "[vehicle]\nmass = 0.06\n[[controllers]]\npreset = \"asosmc\"\n"
      "[[controllers]]\npreset = \"sosmc\"\nalpha = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n";
  const Scenario s =
      FromText(text, {"vehicle.mass=0.08", "limits.max_position=50",
                      "controllers.sosmc.alpha[4]=2.5", "controllers[0].beta[2]=7",
                      "controllers.asosmc.epsilon.yaw=0.3", "simulation.integrator=rk4"});
  EXPECT_EQ(s.simulation.nominal.mass, 0.08);
  EXPECT_EQ(s.simulation.limits.max_position, 50.0);
  EXPECT_EQ(Smc(s.controllers[1]).alpha, (AxisArray{1.0, 1.0, 1.0, 1.0, 2.5, 1.0}));
  // Partial overrides merge into the preset's array (docs/model.md §9 K33 and epsilon).
  EXPECT_EQ(Smc(s.controllers[0]).beta, (AxisArray{0.05, 0.05, 7.0, 12, 12, 12}));
  EXPECT_EQ(Smc(s.controllers[0]).epsilon, (AxisArray{0.65, 0.65, 0.65, 0.5, 0.5, 0.3}));
  EXPECT_EQ(s.simulation.integrator, IntegratorKind::kRk4);
}

TEST(ScenarioOverrides, ValuesAreTomlOrPlainWords) {
  toml::table t;
  ApplyOverride(t, "a.b", "[1, 2, 3]");
  ApplyOverride(t, "a.c", "true");
  ApplyOverride(t, "a.d", "simulink-mambo");
  ApplyOverride(t, "a.e", "\"quoted text\"");
  EXPECT_EQ(t["a"]["b"].as_array()->size(), 3u);
  EXPECT_EQ(t["a"]["c"].value<bool>(), true);
  EXPECT_EQ(t["a"]["d"].value<std::string>(), "simulink-mambo");
  EXPECT_EQ(t["a"]["e"].value<std::string>(), "quoted text");
  // A value cannot smuggle in another key.
  EXPECT_NE(ErrorOf([&] { ApplyOverride(t, "a.f", "1\nb = 2"); }).find("cannot read"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplyOverride(t, "a.b[3]", "4"); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplyOverride(t, "a.c.x", "4"); }).find("is a boolean"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ApplyOverride(t, "a[", "4"); }).find("expected an index"),
            std::string::npos);
}

TEST(ScenarioOverrides, OverriddenValuesAreValidatedWithTheirSource) {
  const std::string e = ErrorOf([] { FromText("", {"vehicle.mass=-1"}); });
  EXPECT_NE(e.find("(--set vehicle.mass=-1)"), std::string::npos) << e;
  EXPECT_NE(e.find("vehicle.mass = -1: must be in [1e-06, 1e+06]"), std::string::npos) << e;
}

TEST(ScenarioRoundTrip, EffectiveTomlLoadsBackToTheSameScenario) {
  const std::string text =
      "name = \"rt\"\ndescription = \"quote \\\" and backslash \\\\ and \\u00e9\"\n"
      "[plant]\nmass = 0.0712345678901234\n"
      "[model.mixer]\npattern = \"custom\"\nmatrix = [[1.0, 1, 1, 1], [1, 0, -1, 0], [0, -1, 0, "
      "1], "
      "[0.1, -0.1, 0.1, -0.1]]\n"
      "[reference]\nkind = \"helix\"\nradius = 0.3\nclimb_rate = 0.1\n"
      "[disturbance]\npreset = \"none\"\n[[disturbance.components]]\naxis = \"pitch\"\n"
      "shape = \"step\"\namplitude = 0.1\nstart_time = 3\nend_time = 4\n"
      "[simulation]\nduration = 10.0\ntiming = \"continuous\"\n"
      "[[metrics.windows]]\nname = \"early\"\nt_start = 0\nt_end = 5\n"
      "[output]\nlog_every = 2\ncsv = false\n"
      "[[controllers]]\nname = \"k32\"\npreset = \"asosmc-beta-k32\"\nmu2_form = \"over-epsilon\"\n"
      "guards = { enabled = false }\nmu_shape = { p = 2.0 }\n";
  const Scenario a = FromText(text);
  const std::string effective = ScenarioToToml(a);
  const Scenario b = ScenarioFromTable(ParseScenarioText(effective, "e.toml"), "e.toml");
  EXPECT_EQ(ScenarioToToml(b), effective);
  EXPECT_EQ(b.description, a.description);
  EXPECT_EQ(b.simulation.plant.mass, 0.0712345678901234);  // full precision kept
  EXPECT_EQ(b.simulation.model.mixer.custom_matrix, a.simulation.model.mixer.custom_matrix);
  EXPECT_EQ(b.simulation.disturbance.components.size(), 1u);
  EXPECT_EQ(b.simulation.disturbance.components[0].end_time, 4.0);
  EXPECT_EQ(b.simulation.metrics.windows.size(), 1u);
  EXPECT_EQ(b.simulation.log_every, 2);
  EXPECT_FALSE(b.simulation.keep_log);
  EXPECT_EQ(Smc(b.controllers[0]).beta, Smc(a.controllers[0]).beta);
  EXPECT_EQ(Smc(b.controllers[0]).mu_shape.p, 2.0);
  EXPECT_FALSE(Smc(b.controllers[0]).guards.enabled);
  EXPECT_EQ(b.controller_presets[0], "asosmc-beta-k32");
}

TEST(ScenarioRoundTrip, EveryShippedScenarioIsAFixedPoint) {
  for (const auto& e : std::filesystem::directory_iterator(clitest::Source("scenarios"))) {
    if (e.path().extension() != ".toml") continue;
    Scenario s = LoadScenario(e.path());
    s.has_sweep_table = false;  // the effective text of a sweep file notes its [sweep] table
    const std::string once = ScenarioToToml(s);
    const std::string twice =
        ScenarioToToml(ScenarioFromTable(ParseScenarioText(once, "x.toml"), "x.toml"));
    EXPECT_EQ(once, twice) << e.path();
  }
}

TEST(ScenarioPreScan, RejectsTheKnownParserDefectsBeforeParsing) {
  for (const std::string bad :
       {"[!", "[[[1]]]", "[[=", "\xEF\xBA\xBF", "[\n", "[ #", "a = 1\n[\t%]"})
    EXPECT_THROW(Parse(bad), ScenarioError) << bad;
}

TEST(ScenarioPreScan, RejectsWhatTheFuzzerFoundCrashingToml) {
  // Each of these reached an assertion or undefined behaviour in toml++ 3.3 (fuzz/).
  for (const std::string bad : {
           "a = [\n  [ {x = [} ],\n]\n",             // '}' where an array expects a value
           "a =[1e\"\xEF\xBB\xAFr\n",                // quote inside a bare token, then non-ASCII
           "a = [6['\"y\xEF\xB2\xBF\n",              // bracket inside a bare token
           "d = \"\"\"x\\\xEF\xBB\x9F\"\"\"\n",      // non-ASCII after a backslash
           "d = \"\"\"x\\\n \xEF\xBA\xBFy\"\"\"\n",  // ... after a line-ending backslash
       })
    EXPECT_THROW(Parse(bad), ScenarioError) << bad;
  // toml++'s formatter mis-sizes floats below 1 in arrays: messages use their own formatting.
  const std::string e = ErrorOf([] { FromText("[vehicle]\nfoo = [-0.5, 0.01, [1e-9]]\n"); });
  EXPECT_NE(e.find("vehicle.foo: unknown key"), std::string::npos) << e;
}

TEST(ScenarioPreScan, AllowsNonAsciiInsideStringsAndComments) {
  EXPECT_NO_THROW(
      Parse("description=\"caf\xC3\xA9\"\na = { b = \"\xC3\xA9\" }\n"
            "x = [ \"\xC3\xA9\", '\xC3\xBC' ]\n[t]\n\"k\" = \"\xC3\xA9\"\n"));
  const std::string ok =
      "# caf\xC3\xA9 comment\nname = \"t\"\ndescription = \"d\xC3\xA9j\xC3\xA0 vu\"\n"
      "[vehicle] # \xE2\x9C\x93\n"
      "preset = 'paper' # literal string\n"
      "[reference]\nkind = \"\"\"paper\"\"\"\n";
  const Scenario s = FromText(ok);
  EXPECT_EQ(s.description, "d\xC3\xA9j\xC3\xA0 vu");
  // Arrays of arrays and inline tables in values are not table headers.
  EXPECT_NO_THROW(Parse("a = [\n  [1, 2],\n  [ {x = 1} ],\n]\n"));
  // Quotes inside multi-line strings do not end them early.
  EXPECT_NO_THROW(Parse("a = \"\"\"x\"\"y\"\"\"\"\nb = '''it''s'''\n"));
  EXPECT_THROW(Parse("a = \"\"\"x\"\"\"\n\xC3\xA9 = 1\n"), ScenarioError);
}

TEST(ScenarioErrors, MessagesNameFileLineColumnKeyValueAndRange) {
  try {
    FromText("name = \"t\"\n[vehicle]\nmass = -2.5\n");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.column(), 8u);
    EXPECT_EQ(e.key_path(), "vehicle.mass");
    EXPECT_EQ(e.value(), "-2.5");
    EXPECT_EQ(e.allowed(), "in [1e-06, 1e+06]");
    EXPECT_EQ(std::string(e.what()),
              "t.toml:3:8: error: vehicle.mass = -2.5: must be in [1e-06, 1e+06]");
  }
}

TEST(ScenarioNames, EveryEnumValueHasOneDistinctName) {
  auto distinct = [](auto table) {
    std::set<std::string_view> names;
    for (const auto& e : table) {
      EXPECT_FALSE(e.name.empty());
      EXPECT_TRUE(names.insert(e.name).second) << e.name;
      EXPECT_EQ(EnumName(e.value), e.name);
      EXPECT_EQ(EnumFromName<std::decay_t<decltype(e.value)>>(e.name), e.value);
    }
  };
  distinct(EnumTable<GravitySign>());
  distinct(EnumTable<Mu2Form>());
  distinct(EnumTable<IntegratorKind>());
  distinct(EnumTable<DesiredAngleDerivative>());
  distinct(EnumTable<Axis>());
  EXPECT_EQ(EnumTable<Axis>().size(), 6u);
  EXPECT_EQ(EnumTable<Mu2Form>().size(), 4u);
}

TEST(ScenarioHelpers, NearestNameAndFnv) {
  EXPECT_EQ(NearestName("mas", {"mass", "gravity"}), "mass");
  EXPECT_EQ(NearestName("zzzzzz", {"mass", "gravity"}), "");
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace quadsmc::scenario
