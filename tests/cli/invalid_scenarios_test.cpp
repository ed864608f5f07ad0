// Table-driven: every validation rule of the scenario format gives exit code 2, a message naming
// the key path and the value (with file, line and column where the value is in the file), and no
// output file.
#include <regex>

#include "cli_test_helpers.hpp"

namespace quadsmc::clitest {
namespace {

struct InvalidCase {
  const char* name;
  const char* toml;                 // the scenario file (nullptr: no file is written)
  std::vector<std::string> extra;   // more arguments after `run FILE --out out`
  std::vector<std::string> expect;  // substrings of the message (key path, value, rule)
  bool located = true;              // the message carries bad.toml:LINE:COLUMN
};

void PrintTo(const InvalidCase& c, std::ostream* os) { *os << c.name; }

// A valid base (run for two seconds by --set), so each case differs from a runnable scenario by
// one thing.
const char* const kBase = "name = \"t\"\n";

std::string Scenario(const char* body) { return std::string(kBase) + body; }

const std::vector<InvalidCase>& Cases() {
  static const std::vector<InvalidCase> cases = {
      // Unknown keys, with a suggestion.
      {"unknown_top_key",
       "vehicel = { mass = 1.0 }\n",
       {},
       {"vehicel", "unknown key", "did you mean 'vehicle'"}},
      {"unknown_nested_key",
       "[vehicle]\nmas = 0.07\n",
       {},
       {"vehicle.mas", "did you mean 'vehicle.mass'"}},
      {"unknown_controller_key",
       "[[controllers]]\npreset = \"asosmc\"\nbetta = 1.0\n",
       {},
       {"controllers.asosmc.betta", "did you mean 'controllers.asosmc.beta'"}},
      {"key_of_other_reference_kind",
       "[reference]\nkind = \"paper\"\nradius = 1.0\n",
       {},
       {"reference.radius", "unknown key"}},
      // Wrong types.
      {"string_for_number",
       "[vehicle]\nmass = \"heavy\"\n",
       {},
       {"vehicle.mass", "\"heavy\"", "a number"}},
      {"table_for_table_key", "vehicle = 3\n", {}, {"vehicle = 3", "a table"}},
      {"float_for_integer",
       "[output]\nlog_every = 1.5\n",
       {},
       {"output.log_every = 1.5", "integer"}},
      {"short_axis_array",
       "[vehicle]\ndrag = [0.1, 0.1]\n",
       {},
       {"vehicle.drag", "array of 6 numbers"}},
      {"bool_for_enum", "[model]\ngravity = true\n", {}, {"model.gravity = true", "\"z-up\""}},
      // Values outside their domain.
      {"negative_mass", "[vehicle]\nmass = -0.1\n", {}, {"vehicle.mass = -0.1", "[1e-06, 1e+06]"}},
      {"zero_mass", "[vehicle]\nmass = 0\n", {}, {"vehicle.mass = 0", "[1e-06, 1e+06]"}},
      {"zero_inertia",
       "[vehicle]\ninertia_x = 0.0\n",
       {},
       {"vehicle.inertia_x = 0", "[1e-12, 1e+06]"}},
      {"negative_plant_inertia",
       "[plant]\ninertia_z = -1e-4\n",
       {},
       {"plant.inertia_z = -1e-04", "[1e-12, 1e+06]"}},
      {"negative_drag_element",
       "[vehicle]\ndrag = [0.01, 0.01, 0.01, -0.5, 0.01, 0.01]\n",
       {},
       {"vehicle.drag[3] = -0.5", "[0, 1000]"}},
      {"nan_mass", "[vehicle]\nmass = nan\n", {}, {"vehicle.mass = nan"}},
      {"inf_position_limit", "[limits]\nmax_position = inf\n", {}, {"limits.max_position = inf"}},
      {"nan_initial_state",
       "[initial]\nposition = [0.0, nan, 0.0]\n",
       {},
       {"initial.position[1] = nan"}},
      {"zero_step", "[simulation]\nstep = 0.0\n", {}, {"simulation.step = 0"}, false},
      {"negative_duration",
       "[simulation]\nstep = 0.005\n",
       {"--set", "simulation.duration=-60"},
       {"simulation.duration = -60", "--set simulation.duration=-60"},
       false},
      {"epsilon_one",
       "[[controllers]]\npreset = \"asosmc\"\nepsilon = [0.65, 0.65, 1.0, 0.5, 0.5, 0.5]\n",
       {},
       {"controllers.asosmc.epsilon[2] = 1", "(0, 1)"}},
      {"epsilon_zero",
       "[[controllers]]\npreset = \"asosmc\"\nepsilon = { roll = 0.0 }\n",
       {},
       {"controllers.asosmc.epsilon[3] = 0", "(0, 1)"}},
      {"negative_gain",
       "[[controllers]]\npreset = \"sosmc\"\ngamma = [0.05, 0.05, -15, 0.4, 0.4, 0.01]\n",
       {},
       {"controllers.sosmc.gamma[2] = -15"}},
      {"tilt_limit_beyond_pi",
       "[limits]\nmax_tilt = 4.0\n",
       {},
       {"limits.max_tilt = 4", "(0, 3.14"}},
      {"zero_yaw_input",
       "[model]\nyaw_input_coefficient = 0.0\n",
       {},
       {"model.yaw_input_coefficient = 0"}},
      {"bad_spin",
       "[model.mixer]\nspin = [-1.0, 2.0, -1.0, 1.0]\n",
       {},
       {"model.mixer.spin[1] = 2", "1 or -1"}},
      // The realism sections (docs/realism.md).
      {"rotor_negative_time_constant",
       "[plant]\nmodel = \"rigid-body\"\n[rotors]\ntime_constant = -1\n",
       {},
       {"rotors.time_constant = -1", "(0, 10]"}},
      {"rotor_speed_max_below_min",
       "[plant]\nmodel = \"rigid-body\"\n[rotors]\nspeed_min = 500\nspeed_max = 100\n",
       {},
       {"rotors.speed_max = 100", "> rotors.speed_min = 500"}},
      {"rotor_unknown_dynamics",
       "[plant]\nmodel = \"rigid-body\"\n[rotors]\ndynamics = \"second-order\"\n",
       {},
       {"rotors.dynamics = \"second-order\"", "\"ideal\" or \"first-order\""}},
      {"rotors_on_the_paper_plant",
       "[plant]\nmodel = \"euler-rate\"\n[rotors]\ndynamics = \"first-order\"\n",
       {},
       {"rotors", "plant.model = \"euler-rate\"", "rigid-body"}},
      {"wind_negative_sigma",
       "[wind]\nmodel = \"dryden\"\nsigma = [-1, 0, 0]\nairspeed = 1.0\n",
       {},
       {"wind.sigma[0] = -1", "[0, 100]"}},
      {"dryden_without_airspeed",
       "[wind]\nmodel = \"dryden\"\n",
       {},
       {"wind.airspeed = (not given)", "mean wind is zero"}},
      {"sensor_delay_beyond_limit",
       "[sensors]\ndelay = 1001\n",
       {},
       {"sensors.delay = 1001", "[0, 1000]"}},
      {"sensor_negative_noise",
       "[sensors]\nposition_noise = -0.1\n",
       {},
       {"sensors.position_noise = -0.1", "[0, 100]"}},
      {"sensors_in_continuous_timing",
       "[sensors]\nposition_noise = 0.1\n[simulation]\ntiming = \"continuous\"\n",
       {},
       {"sensors", "sampled timing"}},
      // Steps that do not divide the duration or the control period.
      {"step_not_dividing_duration",
       "[simulation]\nstep = 0.007\n",
       {},
       {"simulation.step = 0.007", "whole divisor of simulation.duration"}},
      {"control_period_not_multiple",
       "[simulation]\ncontrol_period = 0.0075\n",
       {},
       {"simulation.control_period = 0.0075", "whole multiple of simulation.step"}},
      {"control_period_below_step",
       "[simulation]\ncontrol_period = 0.001\n",
       {},
       {"simulation.control_period = 0.001"}},
      // Names and choices.
      {"unknown_enum",
       "[model]\ngravity = \"down\"\n",
       {},
       {"model.gravity = \"down\"", "\"z-up\" or \"paper-literal\""}},
      {"unknown_integrator",
       "[simulation]\nintegrator = \"rk45\"\n",
       {},
       {"simulation.integrator = \"rk45\"", "did you mean \"rk4\""}},
      {"unknown_vehicle_preset",
       "[vehicle]\npreset = \"parrot\"\n",
       {},
       {"vehicle.preset = \"parrot\"", "simulink-mambo", "crazyflie"}},
      {"unknown_reference_kind",
       "[reference]\nkind = \"circle\"\n",
       {},
       {"reference.kind = \"circle\""}},
      {"unknown_controller_preset",
       "[[controllers]]\npreset = \"lqr\"\n",
       {},
       {"controllers[0].preset = \"lqr\""}},
      {"unknown_controller_kind",
       "[[controllers]]\nkind = \"lqr\"\n",
       {},
       {"controllers[0].kind = \"lqr\"", "smc"}},
      {"ntsmc_even_exponent",
       "[[controllers]]\nkind = \"smc\"\npreset = \"asosmc\"\nterminal_p = 4\nlaw = \"ntsmc\"\n",
       {},
       {"terminal_p", "4"}},
      {"duplicate_controller_names",
       "[[controllers]]\npreset = \"asosmc\"\n[[controllers]]\npreset = \"asosmc\"\n",
       {},
       {"controllers[1].name = \"asosmc\"", "unique"}},
      {"unsafe_controller_name",
       "[[controllers]]\nname = \"../x\"\npreset = \"csmc\"\n",
       {},
       {"controllers[0].name = \"../x\"", "file name"}},
      {"empty_controllers", "controllers = []\n", {}, {"controllers", "at least one"}},
      {"missing_disturbance_axis",
       "[[disturbance.components]]\namplitude = 1.0\n",
       {},
       {"disturbance.components[0].axis", "missing"}},
      {"gust_ending_before_start",
       "[[disturbance.components]]\naxis = \"x\"\nshape = \"step\"\nstart_time = 1.0\nend_time = "
       "0.5\n",
       {},
       {"disturbance.components[0].end_time = 0.5", "> 1"}},
      {"window_ending_before_start",
       "[[metrics.windows]]\nname = \"w\"\nt_start = 1.0\nt_end = 0.5\n",
       {},
       {"metrics.windows[0].t_end = 0.5"}},
      {"window_after_duration",
       "[[metrics.windows]]\nname = \"w\"\nt_start = 5.0\n",
       {},
       {"metrics.windows[0].t_start = 5", "[0, 2]"}},
      {"log_every_zero", "[output]\nlog_every = 0\n", {}, {"output.log_every = 0"}},
      // The memory limit on the logs.
      {"log_beyond_memory_limit",
       "[output]\nmemory_limit_mib = 0.5\n",
       {},
       {"output.memory_limit_mib = 0.5", "MiB, what the run needs (logs "}},
      {"log_beyond_default_limit",
       "[simulation]\nstep = 0.00001\n",
       {"--set", "simulation.duration=2000"},
       {"output.memory_limit_mib = 2048", "what the run needs (logs ", "metrics "},
       false},
      // Malformed TOML and bytes the format rejects.
      {"malformed_toml", "[vehicle\nmass = 1\n", {}, {"malformed TOML"}},
      {"missing_value", "[vehicle]\nmass =\n", {}, {"malformed TOML"}},
      {"duplicate_key", "[vehicle]\nmass = 0.06\nmass = 0.07\n", {}, {"malformed TOML"}},
      {"parser_defect_bang", "[!", {}, {"malformed table header", "'!'"}},
      {"parser_defect_triple_bracket", "[[[1]]]", {}, {"malformed table header", "'['"}},
      {"parser_defect_double_bracket_equals", "[[=", {}, {"malformed table header", "'='"}},
      {"parser_defect_utf8_outside_string", "\xEF\xBA\xBF", {}, {"non-ASCII byte 0xEF"}},
      {"byte_order_mark", "\xEF\xBB\xBFname = \"t\"\n", {}, {"byte-order mark"}},
      {"non_ascii_key", "[vehicle]\nm\xC3\xA4ss = 1.0\n", {}, {"non-ASCII byte 0xC3"}},
      {"control_character", "name = \"t\"\n\x01\n", {}, {"control character 0x01"}},
      // Command-line errors.
      {"missing_file", nullptr, {}, {"missing.toml", "cannot read scenario file"}, false},
      {"output_folder_under_a_file",
       "",
       {"--out", "bad.toml/sub"},
       {"bad.toml", "is not a folder"},
       false},
      {"set_malformed_path",
       "",
       {"--set", "vehicle..mass=1"},
       {"vehicle..mass", "expected a key"},
       false},
      {"set_without_equals", "", {"--set", "vehicle.mass"}, {"expected KEY.PATH=VALUE"}, false},
      {"set_unknown_controller",
       "[[controllers]]\npreset = \"asosmc\"\n",
       {"--set", "controllers.pid.alpha[0]=1"},
       {"controllers.pid.alpha[0]", "no element named 'pid'"},
       false},
      {"set_wrong_type",
       "",
       {"--set", "simulation.step=abc"},
       {"simulation.step = \"abc\"", "a number"},
       false},
      {"set_unknown_key",
       "",
       {"--set", "vehicle.weight=0.07"},
       {"vehicle.weight", "unknown key"},
       false},
      {"set_partial_epsilon",
       "[[controllers]]\npreset = \"asosmc\"\n",
       {"--set", "controllers.asosmc.epsilon[0]=1.5"},
       {"controllers.asosmc.epsilon[0] = 1.5", "(0, 1)"},
       false},
      {"set_index_out_of_range",
       "[vehicle]\ndrag = [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]\n",
       {"--set", "vehicle.drag[6]=0.1"},
       {"vehicle.drag[6]", "out of range"},
       false},
      {"controllers_option_unknown",
       "",
       {"--controllers", "pid"},
       {"--controllers", "'pid'"},
       false},
  };
  return cases;
}

class InvalidScenario : public ::testing::TestWithParam<InvalidCase> {};

TEST_P(InvalidScenario, ExitsTwoNamesKeyAndValueWritesNothing) {
  const InvalidCase& c = GetParam();
  const fs::path d = FreshDir(std::string("invalid_") + c.name);
  std::string file = "missing.toml";
  if (c.toml != nullptr) {
    file = "bad.toml";
    const bool raw = std::string(c.name).rfind("parser_defect", 0) == 0 ||
                     std::string(c.name) == "byte_order_mark";
    WriteText(d / file, raw ? std::string(c.toml) : Scenario(c.toml));
  }
  std::vector<std::string> args = {"run", file, "--no-plot"};
  bool has_out = false;
  for (const std::string& a : c.extra) has_out |= a == "--out";
  if (!has_out) args.insert(args.end(), {"--out", "out"});
  args.insert(args.end(), {"--set", "simulation.duration=2"});
  args.insert(args.end(), c.extra.begin(), c.extra.end());
  const CommandResult r = RunCli(args, d);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const std::string& s : c.expect)
    EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in: " << r.err;
  if (c.located && c.toml != nullptr) {
    EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(bad\.toml:[0-9]+:[0-9]+: error: )")))
        << "no FILE:LINE:COLUMN in: " << r.err;
  }
  EXPECT_FALSE(fs::exists(d / "out")) << "an output folder was created";
  std::vector<std::string> expected_files;
  if (c.toml != nullptr) expected_files.push_back("bad.toml");
  EXPECT_EQ(ListFiles(d), expected_files);
}

INSTANTIATE_TEST_SUITE_P(Rules, InvalidScenario, ::testing::ValuesIn(Cases()),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(InvalidScenarioTable, CoversAtLeastThirtyCases) { EXPECT_GE(Cases().size(), 30u); }

}  // namespace
}  // namespace quadsmc::clitest
