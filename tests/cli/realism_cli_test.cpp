// End to end: the realistic Crazyflie scenario (docs/realism.md) through the built `quadsmc`
// binary. Its outputs carry the realism blocks (the quaternion, the wind, what the sensors
// reported, the rotor saturation fractions), and its effective scenario is a fixed point of
// `quadsmc check`. The invalid realism values are rows of invalid_scenarios_test.cpp's table.
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli_test_helpers.hpp"

namespace quadsmc::clitest {
namespace {

using nlohmann::json;

const char* const kScenario = "scenarios/crazyflie-realistic.toml";

/// The names of a CSV's header line.
std::set<std::string> HeaderOf(const fs::path& csv) {
  std::istringstream in(ReadText(csv));
  std::string line, name;
  std::getline(in, line);
  std::set<std::string> names;
  std::istringstream cells(line);
  while (std::getline(cells, name, ',')) names.insert(name);
  return names;
}

TEST(RealismCli, CrazyflieRunWritesTheRealismOutputs) {
  // Two seconds keep the run short (the suite also runs under AddressSanitizer); every realism
  // effect acts from t = 0.
  const fs::path d = FreshDir("realism_run");
  const CommandResult r = RunCli({"run", Source(kScenario).string(), "--no-plot", "--out", "out",
                                  "--set", "simulation.duration=2"},
                                 d);
  // 3: a flight diverged (the controllers' gains are the paper vehicle's), outputs complete.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.exit_code << ": " << r.err;

  const json metrics = json::parse(ReadText(d / "out" / "metrics.json"));
  ASSERT_EQ(metrics.at("runs").size(), 7u);
  for (const json& run : metrics.at("runs")) {
    const std::string name = run.at("controller").get<std::string>();
    const json& saturation = run.at("rotor_saturation");
    ASSERT_TRUE(saturation.is_object()) << name;
    EXPECT_EQ(saturation.size(), 4u) << name;
    for (const char* w : {"w1", "w2", "w3", "w4"}) {
      const double f = saturation.at(w).get<double>();
      EXPECT_GE(f, 0.0) << name << " " << w;
      EXPECT_LE(f, 1.0) << name << " " << w;
    }
    const std::set<std::string> header = HeaderOf(d / "out" / (name + ".csv"));
    for (const char* c :
         {"qw", "qx", "qy", "qz", "wind_x", "wind_y", "wind_z", "x_meas", "psi_meas", "r_meas"})
      EXPECT_TRUE(header.count(c) == 1) << name << ".csv lacks " << c;
  }
}

TEST(RealismCli, CrazyflieEffectiveScenarioIsAFixedPoint) {
  // Every realism key the scenario leaves out is written by `check`; reading that back adds
  // nothing, so the second print is the first.
  const fs::path d = FreshDir("realism_check");
  const CommandResult check = RunCli({"check", Source(kScenario).string()}, d);
  ASSERT_EQ(check.exit_code, 0) << check.err;
  for (const char* section : {"[rotors]", "[aero]", "[sensors]", "[wind]"})
    EXPECT_NE(check.out.find(section), std::string::npos) << section;
  WriteText(d / "effective.toml", check.out);
  const CommandResult again = RunCli({"check", "effective.toml"}, d);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, check.out);
}

}  // namespace
}  // namespace quadsmc::clitest
