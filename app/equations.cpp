#include "equations.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/model/euler_rate_coefficients.hpp"
#include "quadsmc/model/mixer.hpp"
#include "quadsmc/model/rigid_body_model.hpp"
#include "quadsmc/scenario/names.hpp"

namespace quadsmc::cli {
namespace {

namespace sc = quadsmc::scenario;

// Derived coefficients: 9 significant digits (the raw parameters are printed exactly).
std::string D(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string F(double v) { return FormatDouble(v); }
// "+ 0.5 x" / "- 0.5 x" for a signed coefficient.
std::string Term(double coefficient, const std::string& what) {
  return (coefficient < 0 ? " - " : " + ") + D(std::abs(coefficient)) + " " + what;
}

void Plant(std::ostream& o, const SimulationConfig& sim) {
  const VehicleParameters& p = sim.plant;
  const ModelOptions& m = sim.model;
  // The coefficients the plant integrates, from the same function (docs/model.md §2).
  const EulerRateCoefficients k = EulerRateCoefficientsOf(p, m);
  const double g = k.gravity_signed;
  const bool accel = m.disturbance_mode == DisturbanceMode::kAcceleration;
  auto dist = [&](const char* axis, int i) {
    return accel ? std::string(" + d_") + axis : " + " + D(k.disturbance_gain[i]) + " d_" + axis;
  };
  o << "## Plant (docs/model.md §2, Euler-rate model)\n\n"
    << "State X = [x y z phi theta psi x' y' z' p q r], with p = phi', q = theta', r = psi' "
       "integrated directly (no W(eta), docs/model.md §1). Plant parameters: m = "
    << F(p.mass) << " kg, l = " << F(p.arm_length) << " m, I = diag(" << F(p.inertia_x) << ", "
    << F(p.inertia_y) << ", " << F(p.inertia_z) << ") kg m^2, J_r = " << F(p.rotor_inertia)
    << " kg m^2, g = " << F(p.gravity) << " m/s^2, drag r = (" << F(p.drag[0]) << ", "
    << F(p.drag[1]) << ", " << F(p.drag[2]) << ", " << F(p.drag[3]) << ", " << F(p.drag[4]) << ", "
    << F(p.drag[5]) << ").\n\n```\n"
    << "x''     = " << D(k.inv_mass) << " u1 (cos phi sin theta cos psi + sin phi sin psi)"
    << Term(-k.lin_drag_over_mass[0], "x'") << dist("x", 0) << "\n"
    << "y''     = " << D(k.inv_mass) << " u1 (cos phi sin theta sin psi - sin phi cos psi)"
    << Term(-k.lin_drag_over_mass[1], "y'") << dist("y", 1) << "\n"
    << "z''     = " << D(k.inv_mass) << " u1 cos phi cos theta" << (g < 0 ? " - " : " + ")
    << F(std::abs(g)) << Term(-k.lin_drag_over_mass[2], "z'") << dist("z", 2) << "\n"
    << "phi''   =" << Term(k.roll_coupling, "q r") << Term(k.roll_gyro, "q omega")
    << Term(k.roll_input, "u2") << Term(-k.roll_drag, "p") << dist("phi", 3) << "\n"
    << "theta'' =" << Term(k.pitch_coupling, "p r") << Term(k.pitch_gyro, "p omega")
    << Term(k.pitch_input, "u3") << Term(-k.pitch_drag, "q") << dist("theta", 4) << "\n"
    << "psi''   =" << Term(k.yaw_coupling, "p q") << Term(k.yaw_input, "u4")
    << Term(-k.yaw_drag, "r") << dist("psi", 5) << "\n```\n\n"
    << "Options in force: gravity " << sc::EnumName(m.gravity) << ", pitch gyroscopic sign "
    << sc::EnumName(m.pitch_gyro) << ", yaw input coefficient c = " << F(m.yaw_input_coefficient)
    << ", yaw drag " << sc::EnumName(m.yaw_drag) << ", disturbance as "
    << sc::EnumName(m.disturbance_mode) << " (docs/model.md §13 items 1-4, 15).\n\n";

  const Mixer mixer(p, m.mixer);
  o << "## Mixer (docs/model.md §3, Eq. 2), pattern " << sc::EnumName(m.mixer.pattern) << "\n\n"
    << "u = M w^2 with w_i the rotor speeds [rad/s]; u1..u3 in N, u4 in N m.\n\n```\n";
  for (int i = 0; i < 4; ++i) {
    o << "u" << i + 1 << " =";
    for (int j = 0; j < 4; ++j) o << Term(mixer.matrix()(i, j), "w" + std::to_string(j + 1) + "^2");
    o << "\n";
  }
  o << "omega =";
  for (int j = 0; j < 4; ++j) o << Term(mixer.spin()[j], "w" + std::to_string(j + 1));
  o << "   (signed rotor speed about body +z, gyroscopic terms)\n```\n\n"
    << "w_i^2 = (M^-1 u)_i" << (m.mixer.clamp_negative_squares ? ", clamped at 0," : ",")
    << " then w_i = sqrt(w_i^2).\n\n";
}

void Conventions(std::ostream& o) {
  o << "## Conventions (docs/model.md §1, §3)\n\n"
    << "- World frame: z up (ENU-like). Body frame: x forward, y left, z up; thrust along body "
       "+z.\n"
    << "- Attitude: Z-Y-X Euler angles (yaw psi, pitch theta, roll phi); thrust direction in the "
       "world R e_z = (c phi s theta c psi + s phi s psi, c phi s theta s psi - s phi c psi, "
       "c phi c theta).\n"
    << "- Inputs: u1 total thrust [N] (> 0 lifts); u2 roll input [N] (roll torque l u2, > 0 "
       "rolls right side down: +phi); u3 pitch input [N] (pitch torque l u3, > 0 gives +theta, "
       "nose down); u4 yaw torque [N m] (> 0 gives +psi, counter-clockwise seen from above).\n"
    << "- Rotors (spec-plus pattern): rotor 1 on the +y arm, 2 on +x, 3 on -y, 4 on -x; rotors "
       "2 and 4 spin about +z (counter-clockwise seen from above), 1 and 3 about -z.\n"
    << "- Errors e = actual - reference; yaw error wrapped to [-pi, pi); sgn(0) = 0.\n\n";
}

void Controller(std::ostream& o, const ControllerConfig& c, const VehicleParameters& n,
                const ModelOptions& model) {
  auto arr = [](const AxisArray& a) {
    std::string s = "(";
    for (std::size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + F(a[i]);
    return s + ")";
  };
  const bool literal = c.error_term == EquivalentErrorTerm::kPaperLiteral;
  const std::string e_term = literal ? "e" : "e'";
  // The coefficients the controller's equivalent control uses (docs/model.md §6).
  const EulerRateCoefficients k = EulerRateCoefficientsOf(n, model, c.yaw_drag);
  o << "### Controller `" << c.name << "` (law " << sc::EnumName(c.law) << ")\n\n"
    << "Sliding surfaces s_i = c_i e_i + e_i' with c = " << arr(c.surface_slope)
    << " for (x, y, z, roll, pitch, yaw) (docs/model.md §5). Equivalent control with the nominal "
       "parameters ([vehicle]), error term -c "
    << e_term << " (docs/model.md §6):\n\n```\n";
  const auto& cs = c.surface_slope;
  o << "u_x = " << F(n.mass) << " [ -" << F(cs[0]) << " " << e_term << "_x + x_d''"
    << Term(k.drag_per_mass[0], "x'") << " + R_1 ]\n"
    << "u_y = " << F(n.mass) << " [ -" << F(cs[1]) << " " << e_term << "_y + y_d''"
    << Term(k.drag_per_mass[1], "y'") << " + R_2 ]\n"
    << "u_z = " << F(n.mass) << " [ -" << F(cs[2]) << " " << e_term << "_z + z_d'' + "
    << F(n.gravity) << Term(k.drag_per_mass[2], "z'") << " + R_3 ]\n"
    << "theta_d = atan((u_x cos psi_d + u_y sin psi_d) / u_z)\n"
    << "phi_d   = atan(cos theta_d (u_x sin psi_d - u_y cos psi_d) / u_z)\n"
    << "u1 = "
    << (c.thrust_angles == ThrustAngles::kNorm      ? "|(u_x, u_y, u_z)|"
        : c.thrust_angles == ThrustAngles::kDesired ? "u_z / (cos phi_d cos theta_d)"
                                                    : "u_z / (cos phi cos theta)")
    << "\n"
    << "u2 = " << D(k.roll_scale) << " [ -" << F(cs[3]) << " " << e_term << "_phi + phi_d''"
    << Term(-k.roll_coupling, "q r") << Term(k.roll_drag, "p") << " + R_4 ]\n"
    << "u3 = " << D(k.pitch_scale) << " [ -" << F(cs[4]) << " " << e_term << "_theta + theta_d''"
    << Term(-k.pitch_coupling, "p r") << Term(k.pitch_drag, "q") << " + R_5 ]\n"
    << "u4 = " << D(k.yaw_scale) << " [ -" << F(cs[5]) << " " << e_term << "_psi + psi_d''"
    << Term(-k.yaw_coupling, "p q") << Term(k.yaw_drag, "r") << " + R_6 ]\n```\n\n";
  o << "Desired-angle derivatives: " << sc::EnumName(c.desired_derivative);
  if (c.desired_derivative == DesiredAngleDerivative::kCommandFilter)
    o << " (w_n = " << F(c.filter_natural_frequency) << " rad/s)";
  o << "; angle limits " << sc::EnumName(c.angle_limits) << "; guards "
    << (c.guards.enabled ? "on (u_z >= " + F(c.guards.min_vertical_thrust_ratio) +
                               " m g, cos phi cos theta >= " + F(c.guards.min_tilt_cosine) + ")"
                         : std::string("off"))
    << ".\n\nReaching part R_i (docs/model.md §7), gains in acceleration units:\n\n```\n";
  switch (c.law) {
    case ReachingLaw::kCsmc:
      o << "R_i = -K_i sgn(s_i),  K = " << arr(c.switching_gain) << "\n";
      break;
    case ReachingLaw::kSosmc:
      o << "R_i = -alpha_i |s_i|^(1/2) sgn(s_i) + z_i,   z_i' = -gamma_i sgn(s_i),  z_i(0) = 0\n"
        << "alpha = " << arr(c.alpha) << "\ngamma = " << arr(c.gamma) << "\n";
      break;
    case ReachingLaw::kAsosmc:
      o << "R_i = -alpha_i |s_i|^(1/2) sgn(s_i) - beta_i mu1(s_i) s_i + z_i,\n"
        << "z_i' = -gamma_i mu2(s_i) sgn(s_i),  z_i(0) = 0\n"
        << "alpha = " << arr(c.alpha) << "\nbeta  = " << arr(c.beta) << "\ngamma = " << arr(c.gamma)
        << "\neps   = " << arr(c.epsilon) << "\n"
        << "E(s) = exp(-" << F(c.mu_shape.alpha) << " |s|^" << F(c.mu_shape.p) << ")\n"
        << "mu1(s) = "
        << (c.mu1_form == Mu1Form::kInverted ? "1 / (eps + (1 - eps) E(s))"
                                             : "eps + (1 - eps) E(s)")
        << "   (" << sc::EnumName(c.mu1_form) << ")\n"
        << "mu2(s) = "
        << (c.mu2_form == Mu2Form::kRatio         ? "(1 - E(s)) / (eps + (1 - eps) E(s))"
            : c.mu2_form == Mu2Form::kOverEpsilon ? "(1 - E(s)) / eps"
            : c.mu2_form == Mu2Form::kUnity       ? "1"
                                                  : "1 / (eps + (eps - 1) E(s))")
        << "   (" << sc::EnumName(c.mu2_form) << ")\n";
      break;
    case ReachingLaw::kCsmcBoundaryLayer:
      o << "R_i = -K_i sat(s_i / Phi_i),  K = " << arr(c.switching_gain)
        << "\nPhi = " << arr(c.boundary_layer) << "   (docs/baselines.md §3)\n"
        << "ultimate bound |e_i| <= Phi_i / c_i once |s_i| <= Phi_i\n";
      break;
    case ReachingLaw::kNtsmc:
      o << "NTSMC (docs/baselines.md §4) replaces the surfaces and the -c_i e_i' terms above:\n"
        << "s_i = e_i + sig(e_i')^(p/q) / beta_i,  p/q = " << c.terminal_p << "/" << c.terminal_q
        << ",  beta = " << arr(c.terminal_beta) << "\n"
        << "-c_i e_i'  ->  -beta_i (q/p) sig(e_i')^(2 - p/q),   sig(x)^a = |x|^a sgn(x)\n"
        << "R_i = -K_i sgn(s_i),  K = " << arr(c.switching_gain) << "\n";
      break;
  }
  o << "```\n\n";
}

std::string V3(const Vec3& v) { return "(" + F(v[0]) + ", " + F(v[1]) + ", " + F(v[2]) + ")"; }

void RigidBodyPlant(std::ostream& o, const SimulationConfig& sim) {
  const VehicleParameters& p = sim.plant;
  const RotorConfig& rot = sim.rotors;
  const AeroConfig& aero = sim.aero;
  const Mat3 j = p.InertiaMatrix();
  o << "## Plant (docs/realism.md §1-3, rigid-body model)\n\n"
    << "State X = [p v q omega w], 17 states: world position and velocity (z up), the body-to-"
       "world unit quaternion (renormalised after every step), body rates, rotor speeds. "
       "Plant parameters: m = "
    << F(p.mass) << " kg, l = " << F(p.arm_length) << " m, J = [" << V3(j.row(0).transpose())
    << ", " << V3(j.row(1).transpose()) << ", " << V3(j.row(2).transpose())
    << "] kg m^2, J_r = " << F(p.rotor_inertia) << " kg m^2, g = " << F(p.gravity)
    << " m/s^2, drag r = (" << F(p.drag[0]) << ", " << F(p.drag[1]) << ", " << F(p.drag[2])
    << ", " << F(p.drag[3]) << ", " << F(p.drag[4]) << ", " << F(p.drag[5]) << "), b = "
    << F(p.thrust_coefficient) << " N s^2, a = " << F(p.torque_coefficient) << " N m s^2.\n\n"
    << "```\n"
    << "p'       = v\n"
    << "m v'     = R (0, 0, T) - diag(r1, r2, r3) v_air - R diag" << V3(aero.body_drag)
    << " R^T v_air + R sum F_i + m g_signed e_z + d_F,  v_air = v - wind\n"
    << "q'       = 1/2 q (x) (0, omega)\n"
    << "J omega' = (l u2, l u3, c u4) - (r4 l p, r5 l q, r6 r) - omega x J omega"
    << (rot.gyroscopic ? " - omega x (0, 0, J_r Omega)" : "") << " + sum r_i x F_i + d_tau\n"
    << "(T, u2, u3, u4) = M w^2 of the actual speeds;  F_i = -w_i diag(" << F(aero.rotor_drag_xy)
    << ", " << F(aero.rotor_drag_xy) << ", " << F(aero.rotor_drag_z)
    << ") (R^T v_air + omega x r_i)\n"
    << "w_cmd = clip(sqrt(M^-1 u), " << F(rot.speed_min) << ", "
    << (std::isfinite(rot.speed_max) ? F(rot.speed_max) : std::string("inf")) << ") rad/s;  "
    << (rot.dynamics == RotorDynamics::kFirstOrder
            ? "w' = (w_cmd - w) / " + F(rot.time_constant) + " s"
            : std::string("w = w_cmd (ideal)"))
    << "\n```\n\nThe controllers see Z-Y-X Euler angles of R and their rates W(eta)^-1 omega.\n\n";
}

void Controller(std::ostream& o, const PidConfig& c, const VehicleParameters& n,
                const ModelOptions& model) {
  o << "### Controller `" << c.name << "` (kind pid, the PX4 cascade, docs/baselines.md §1)\n\n"
    << "```\n"
    << "v_sp = Kp (p_d - p) + v_d,  Kp = " << V3(c.position_gain)
    << ";  |v_sp,xy| <= " << F(c.max_horizontal_speed) << ", v_sp,z in [-" << F(c.max_descent_rate)
    << ", " << F(c.max_climb_rate) << "] m/s\n"
    << "a_sp = Kv (v_sp - v) + Ki int(v_sp - v) - Kd v' + a_d,  Kv = " << V3(c.velocity_p)
    << ", Ki = " << V3(c.velocity_i) << ", Kd = " << V3(c.velocity_d) << "\n"
    << "F = m (a_sp + g e3),  m = " << F(n.mass) << ";  tilt <= " << F(c.tilt_limit_deg)
    << " deg;  |F| in [" << F(c.min_thrust_fraction) << ", 1] x " << F(c.thrust_to_weight)
    << " m g;  integral clamped at " << F(c.velocity_integral_limit) << " m/s^2 (anti-windup)\n"
    << "q_d from F and psi_d;  w_sp = K_att 2 sgn(q_e,w) q_e,vec (yaw weight " << F(c.yaw_weight)
    << "),  K_att = " << V3(c.attitude_gain) << ",  |w_sp| <= " << V3(c.rate_limit_deg_s)
    << " deg/s\n"
    << "tau_n = P (w_sp - w) + I int(w_sp - w) - D w',  P = " << V3(c.rate_p)
    << ", I = " << V3(c.rate_i) << ", D = " << V3(c.rate_d)
    << ", |I int| <= " << V3(c.rate_integral_limit) << "\n"
    << "tau = J alpha_ref tau_n,  J = (" << F(n.inertia_x) << ", " << F(n.inertia_y) << ", "
    << F(n.inertia_z) << "),  alpha_ref = " << V3(c.torque_authority) << " rad/s^2\n"
    << "u1 = F . R e3,  u2 = tau_x / l,  u3 = tau_y / l,  u4 = tau_z / c,  l = " << F(n.arm_length)
    << ", c = " << F(model.yaw_input_coefficient) << "\n```\n\n";
}

void Controller(std::ostream& o, const Se3Config& c, const VehicleParameters& n,
                const ModelOptions& model) {
  o << "### Controller `" << c.name
    << "` (kind se3, Lee, Leok and McClamroch 2010, docs/baselines.md §2)\n\n"
    << "```\n"
    << "F = m (-Kp e_x - Kv e_v + a_d + g e3),  m = " << F(n.mass)
    << ", Kp = " << V3(c.position_gain) << ", Kv = " << V3(c.velocity_gain) << "\n"
    << "b3d = F / |F|,  b2d = b3d x (cos psi_d, sin psi_d, 0) / |..|,  b1d = b2d x b3d,  "
       "R_d = [b1d b2d b3d]\n"
    << "e_R = 1/2 (R_d^T R - R^T R_d)^vee,  e_W = W - R^T R_d W_d\n"
    << "M = J (-" << F(c.attitude_gain) << " e_R - " << F(c.rate_gain) << " e_W) + W x J W,  J = ("
    << F(n.inertia_x) << ", " << F(n.inertia_y) << ", " << F(n.inertia_z) << ")\n"
    << "u1 = F . R e3,  u2 = M_x / l,  u3 = M_y / l,  u4 = M_z / c,  l = " << F(n.arm_length)
    << ", c = " << F(model.yaw_input_coefficient) << "\n```\n\n";
}

void Controller(std::ostream& o, const OpenLoopConfig& c, const VehicleParameters& n,
                const ModelOptions&) {
  o << "### Controller `" << c.name << "` (kind open-loop, docs/realism.md)\n\n"
    << "```\n"
    << "u1 = " << F(c.thrust_to_weight) << " m g,  m = " << F(n.mass) << ", g = " << F(n.gravity)
    << ";  u2 = u3 = u4 = 0\n```\n\n";
}

}  // namespace

void WriteEquations(const scenario::Scenario& s, std::ostream& o) {
  const SimulationConfig& sim = s.simulation;
  o << "# Equations of scenario `" << s.name << "`\n\n"
    << "Generated by `quadsmc equations` from the effective scenario (sections of docs/model.md "
       "cited). "
       "Numbers are the values in force; derived coefficients are rounded to 9 digits.\n\n";
  Conventions(o);
  if (sim.plant_model == RigidBodyModel::kName)
    RigidBodyPlant(o, sim);
  else
    Plant(o, sim);
  if (sim.wind.model != WindModel::kNone) {
    const DrydenParameters d = WindField(sim.wind, sim.step).parameters();
    o << "## Wind (docs/realism.md §4): " << sc::EnumName(sim.wind.model) << "\n\n"
      << "mean " << V3(sim.wind.mean) << " m/s, held over each step h, through the drag on v_air";
    if (sim.wind.model == WindModel::kDryden)
      o << "; Dryden sigma (u, v, w) = " << V3(d.sigma) << " m/s, L = " << V3(d.length)
        << " m, V = " << F(d.airspeed) << " m/s, seed " << sim.wind.seed;
    o << ".\n\n";
  }
  if (sim.sensors.enabled()) {
    const SensorConfig& c = sim.sensors;
    o << "## Sensors (docs/realism.md §5)\n\n"
      << "The controllers see the truth + N(0, sd^2): position " << F(c.position_noise)
      << " m, velocity " << F(c.velocity_noise) << " m/s, attitude " << F(c.attitude_noise)
      << " rad, rates " << F(c.rate_noise) << " rad/s; rate bias walk " << F(c.gyro_bias_walk)
      << " rad/s/sqrt(s); delayed " << c.delay << " control periods; seed " << c.seed << ".\n\n";
  }
  o << "## Reference (docs/model.md §11): kind " << ReferenceKindName(sim.reference) << "\n\n";
  if (const auto* p = std::get_if<PaperTrajectory>(&sim.reference)) {
    o << "x_d = " << F(p->amplitude) << " sin(" << F(p->angular_frequency)
      << " t), y_d = " << F(p->amplitude) << " cos(" << F(p->angular_frequency)
      << " t), z_d = " << F(p->step_height) << " H(t - " << F(p->step_time)
      << "), psi_d = " << F(p->yaw) << "; analytic x_d', x_d'', y_d', y_d''; z_d' = z_d'' = 0.\n\n";
  } else if (const auto* h = std::get_if<HoverReference>(&sim.reference)) {
    o << "Hold (" << F(h->position.x()) << ", " << F(h->position.y()) << ", " << F(h->position.z())
      << ") m, psi_d = " << F(h->yaw) << ".\n\n";
  } else if (const auto* x = std::get_if<HelixReference>(&sim.reference)) {
    o << "x_d = " << F(x->center.x()) << " + " << F(x->radius) << " cos(" << F(x->angular_frequency)
      << " t + " << F(x->phase) << "), y_d = " << F(x->center.y()) << " + " << F(x->radius)
      << " sin(" << F(x->angular_frequency) << " t + " << F(x->phase)
      << "), z_d = " << F(x->center.z()) << " + " << F(x->climb_rate) << " t, psi_d = " << F(x->yaw)
      << ".\n\n";
  } else if (const auto* f = std::get_if<FigureEightReference>(&sim.reference)) {
    o << "x_d = " << F(f->center.x()) << " + " << F(f->amplitude_x) << " sin("
      << F(f->angular_frequency) << " t), y_d = " << F(f->center.y()) << " + " << F(f->amplitude_y)
      << " sin(" << F(f->angular_frequency) << " t) cos(" << F(f->angular_frequency)
      << " t), z_d = " << F(f->center.z()) << ", psi_d = " << F(f->yaw) << ".\n\n";
  }
  o << "## Disturbance (docs/model.md §10)\n\n";
  const DisturbanceSpec& d = sim.disturbance;
  if (d.components.empty()) o << "None.\n\n";
  for (const DisturbanceComponent& c : d.components) {
    o << "- d_" << kAxisNames[static_cast<std::size_t>(c.axis)]
      << " += " << D(d.scale * c.amplitude);
    if (c.shape == DisturbanceShape::kSinusoid) {
      o << " sin(" << F(c.frequency) << (c.time_shifted ? " (t - " + F(c.start_time) + ")" : " t")
        << " + " << F(c.phase) << ")";
    }
    o << " for " << F(c.start_time) << " <= t"
      << (std::isfinite(c.end_time) ? " < " + F(c.end_time) : std::string()) << "\n";
  }
  o << "\n## Controllers\n\n";
  for (const AnyControllerConfig& c : s.controllers)
    std::visit([&](const auto& k) { Controller(o, k, sim.nominal, sim.model); }, c);
  o << "## Solver and timing (docs/model.md §11, §14)\n\n"
    << "Integrator " << sc::EnumName(sim.integrator) << ", fixed step h = " << F(sim.step)
    << " s, duration " << F(sim.duration) << " s; controller " << sc::EnumName(sim.timing);
  if (sim.timing == ControllerTiming::kSampled)
    o << " at Ts = " << F(sim.control_period)
      << " s (zero-order hold, integral states by forward Euler after use)";
  else
    o << " (evaluated at every integrator stage; integral states are ODE states)";
  o << ". Initial state: position (" << F(sim.initial.position.x()) << ", "
    << F(sim.initial.position.y()) << ", " << F(sim.initial.position.z())
    << ") m, all other states as given in [initial].\n";
}

}  // namespace quadsmc::cli
