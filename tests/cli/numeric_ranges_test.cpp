// Property: every numeric key of the effective paper scenario has a range that keeps the flight
// finite. Each key (and each array element) is set in turn to +-1e300, +-1e-300 and 0; the
// scenario must then be rejected (a ScenarioError, exit 2 of `quadsmc run`) or fly its first
// second with every logged value finite.
//
// In process, through the loader and Simulate that `quadsmc run` calls: about 1500 flights, a
// few seconds here against several minutes as separate processes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cli_test_helpers.hpp"
#include "quadsmc/common/validation.hpp"
#include "quadsmc/scenario/scenario.hpp"
#include "quadsmc/simulation/simulation.hpp"

namespace quadsmc::clitest {
namespace {

namespace sc = quadsmc::scenario;

// A range as the messages write it: "in [lo, hi]", "in (lo, hi]", "in the open interval (lo, hi)".
const std::regex kInterval(R"(([\[(])([^,\s]+), ([^\])\s]+)([\])]))");

// The key path of every number below `n`: "vehicle.mass", "vehicle.drag[3]",
// "model.mixer.matrix[1][2]", "controllers.asosmc.beta[2]" (controllers by name, as --set does).
void NumericKeys(const toml::node& n, const std::string& path, std::vector<std::string>& out) {
  if (n.is_number()) {
    out.push_back(path);
  } else if (const toml::table* t = n.as_table()) {
    for (const auto& [k, v] : *t)
      NumericKeys(v, path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()), out);
  } else if (const toml::array* a = n.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const toml::table* element = e.as_table();
      if (element != nullptr && element->contains("name"))
        NumericKeys(e, path + "." + element->get("name")->as_string()->get(), out);
      else
        NumericKeys(e, path + "[" + std::to_string(i) + "]", out);
    }
  }
}

// What is not finite in the first second of every controller's flight, or "".
// A key under controllers.<name>. acts on that controller alone: only it is flown.
std::string NonFiniteFlight(const sc::Scenario& s, const std::string& key = "") {
  for (const AnyControllerConfig& c : s.controllers) {
    const std::string& name = ControllerName(c);
    const std::string own = "controllers." + name + ".";
    if (key.rfind("controllers.", 0) == 0 && key.rfind(own, 0) != 0) continue;
    const RunResult r = Simulate(s.simulation, c);
    if (r.reason == DivergenceReason::kNonFiniteState) return name + ": " + r.Describe();
    for (const LogRow& row : r.log) {
      // A LogRow is doubles only (a static_assert of log.hpp).
      const auto* v = reinterpret_cast<const double*>(&row);
      for (std::size_t i = 0; i < sizeof(LogRow) / sizeof(double); ++i)
        if (!std::isfinite(v[i]))
          return name + ": a non-finite log value at t = " + FormatDouble(row.t);
    }
  }
  return "";
}

// The effective scenario of a scenario file (what `quadsmc check` prints) for one second, with
// the disturbance from t = 0 and the z step at 0.5 s, so that their keys act within it. A
// non-empty `fly` keeps only the controllers of those names.
toml::table Base(const char* file, const std::vector<std::string>& fly = {}) {
  const sc::Scenario paper = sc::LoadScenario(Source(file));
  toml::table t = sc::ParseScenarioText(sc::ScenarioToToml(paper), "effective.toml");
  for (const char* o : {"simulation.duration=1", "disturbance.onset=0", "reference.step_time=0.5"})
    sc::ApplyOverrideAssignment(t, o);
  if (!fly.empty()) {
    toml::array& controllers = *t.get_as<toml::array>("controllers");
    for (std::size_t i = controllers.size(); i-- > 0;) {
      const std::string name = controllers[i].as_table()->get("name")->as_string()->get();
      if (std::find(fly.begin(), fly.end(), name) == fly.end())
        controllers.erase(controllers.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  return t;
}

// Each numeric key of `file`'s effective scenario whose path starts with one of `prefixes`, in
// turn at +-1e300, +-1e-300 and 0, flying the `controllers` controllers of `fly` (all if empty);
// then the more than `min_edges` closed ends of their ranges.
void CheckEveryNumericKey(const char* file, std::size_t controllers,
                          const std::vector<std::string>& prefixes, std::size_t min_keys,
                          std::size_t min_edges = 100, const std::vector<std::string>& fly = {}) {
  const toml::table base = Base(file, fly);
  {
    const sc::Scenario s = sc::ScenarioFromTable(base, "base");
    ASSERT_EQ(NonFiniteFlight(s), "") << "the base itself";
    ASSERT_EQ(s.controllers.size(), controllers);
  }
  std::vector<std::string> keys;
  NumericKeys(base, "", keys);
  // [plant] takes the [vehicle] keys; a plant that differs from what the controllers assume is
  // its own case (the controllers do not cancel it).
  for (std::size_t i = 0, n = keys.size(); i < n; ++i)
    if (keys[i].rfind("vehicle.", 0) == 0) keys.push_back("plant." + keys[i].substr(8));
  std::erase_if(keys, [&](const std::string& k) {
    return std::none_of(prefixes.begin(), prefixes.end(),
                        [&](const std::string& p) { return k.rfind(p, 0) == 0; });
  });
  ASSERT_GT(keys.size(), min_keys) << "the walk found too few keys";

  int rejected = 0, flown = 0;
  std::set<std::string> edges;  // "key=end" for the closed ends of the ranges the messages state
  for (const std::string& key : keys) {
    for (const char* value : {"1e300", "-1e300", "1e-300", "-1e-300", "0"}) {
      const std::string assignment = key + "=" + value;
      toml::table t = base;
      sc::ApplyOverrideAssignment(t, assignment);
      sc::Scenario s;
      try {
        s = sc::ScenarioFromTable(t, "effective.toml");
      } catch (const sc::ScenarioError& e) {
        ++rejected;
        // Exit 2 with a message that names the key it rejects.
        EXPECT_FALSE(e.key_path().empty()) << assignment << ": " << e.what();
        std::smatch m;
        if (e.key_path() == key && std::regex_search(e.allowed(), m, kInterval)) {
          if (m[1] == "[") edges.insert(key + "=" + m[2].str());
          if (m[4] == "]") edges.insert(key + "=" + m[3].str());
        }
        continue;
      }
      ++flown;
      EXPECT_EQ(NonFiniteFlight(s, key), "") << "--set " << assignment << " is accepted";
    }
  }
  // Both outcomes occur: the property tests the ranges, not only the loader's rejections.
  EXPECT_GT(rejected, 0);
  EXPECT_GT(flown, 0);

  // The ends of each range are accepted and keep the flight finite too.
  ASSERT_GT(edges.size(), min_edges);
  for (const std::string& assignment : edges) {
    toml::table t = base;
    sc::ApplyOverrideAssignment(t, assignment);
    try {
      EXPECT_EQ(NonFiniteFlight(sc::ScenarioFromTable(t, "effective.toml"),
                                assignment.substr(0, assignment.find('='))),
                "")
          << "--set " << assignment << " (an end of its range)";
    } catch (const sc::ScenarioError& e) {
      // The end of one key's range may break a rule of another key that depends on it
      // (terminal_p's range follows terminal_q); that rule names the other key.
      const std::string key = assignment.substr(0, assignment.find('='));
      if (e.key_path() == key)
        ADD_FAILURE() << "--set " << assignment << " is an end of its range, but: " << e.what();
    }
  }
}

TEST(NumericRanges, EveryNumericKeyAtAnExtremeIsRejectedOrFliesFinite) {
  CheckEveryNumericKey("scenarios/paper.toml", 3, {""}, 180);
}

// The baselines' own keys (docs/baselines.md): the boundary layer, NTSMC, PID and SE(3), and
// the paper laws' keys flown beside them (the rest is the paper scenario's, tested above).
TEST(NumericRanges, EveryBaselineKeyAtAnExtremeIsRejectedOrFliesFinite) {
  CheckEveryNumericKey("scenarios/baselines.toml", 7, {"controllers."}, 150);
}

// The realism sections' keys (docs/realism.md) on the rigid body with every effect on. Two
// controllers keep it short (the rest of the scenario is tested above): a sliding-mode law and
// the PID baseline.
TEST(NumericRanges, EveryRealismKeyAtAnExtremeIsRejectedOrFliesFinite) {
  CheckEveryNumericKey("scenarios/crazyflie-realistic.toml", 2,
                       {"rotors.", "aero.", "sensors.", "wind."}, 18, 25, {"asosmc", "pid"});
}

}  // namespace
}  // namespace quadsmc::clitest
