// The rigid-body plant (docs/realism.md): conservation laws of torque-free motion, agreement with
// the paper's Euler-rate model at small angles (docs/model.md §2), rotor lag and saturation,
// hover, the measurement seam, and validation of the rotor, aero and inertia settings.
#include "quadsmc/model/rigid_body_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "quadsmc/common/validation.hpp"
#include "quadsmc/integration/explicit_rk.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "quadsmc/simulation/concepts.hpp"
#include "test_helpers.hpp"

namespace quadsmc {
namespace {

using testing::NearMax;
using State = RigidBodyModel::State;

static_assert(PlantModel<RigidBodyModel>);
static_assert(HasPostStep<RigidBodyModel>);

/// A small asymmetric vehicle with all three products of inertia (J positive definite).
VehicleParameters AsymmetricVehicle() {
  VehicleParameters p = SimulinkMamboParameters();
  p.inertia_x = 2.0e-5;
  p.inertia_y = 3.0e-5;
  p.inertia_z = 4.5e-5;
  p.inertia_xy = 2.0e-6;
  p.inertia_xz = -1.5e-6;
  p.inertia_yz = 3.0e-6;
  return p;
}

/// Integrates the plant with RK4 and PostStep from x over `duration` at step h, input held.
State Fly(const RigidBodyModel& plant, State x, const RigidBodyModel::Input& in, double duration,
          double h) {
  RkWorkspace<ClassicalRk4Tableau, State> w;
  auto f = [&](double, const State& s, State& sdot) {
    plant.Derivative(s, in, Vec6::Zero(), sdot);
  };
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) {
    ExplicitRkStep<ClassicalRk4Tableau>(f, k * h, h, x, w);
    plant.PostStep(x);
  }
  return x;
}

TEST(RigidBodyModel, TorqueFreeMotionConservesAngularMomentumAndEnergyToFourthOrder) {
  const VehicleParameters p = AsymmetricVehicle();
  const RigidBodyModel plant(p, ModelOptions{}, RotorConfig{}, AeroConfig{});
  const Mat3 j = p.InertiaMatrix();
  InitialCondition c;
  c.euler = Vec3(0.3, -0.2, 1.0);
  c.body_rates = Vec3(3.0, -2.0, 5.0);  // [rad/s], no principal axis
  c.rotor_speeds = Vec4::Zero();
  const State x0 = plant.StateFrom(c);
  const RigidBodyModel::Input off = plant.PrepareInput(Vec4::Zero());  // no thrust, no torque
  auto momentum = [&](const State& x) {
    return Vec3(RigidBodyModel::RotationOf(x) * (j * x.segment<3>(10)));
  };
  auto energy = [&](const State& x) {
    const Vec3 w = x.segment<3>(10);
    return 0.5 * w.dot(j * w);
  };
  // The largest relative errors along the flight (their sign changes, so an end-point error
  // alone may pass through zero).
  double dl[2] = {0, 0}, de[2] = {0, 0}, norm_error = 0.0;
  RkWorkspace<ClassicalRk4Tableau, State> w;
  auto f = [&](double, const State& s, State& sdot) {
    plant.Derivative(s, off, Vec6::Zero(), sdot);
  };
  for (int k = 0; k < 2; ++k) {
    const double h = 0.005 / (1 << k);
    State x = x0;
    for (int i = 0; i < std::lround(2.0 / h); ++i) {
      ExplicitRkStep<ClassicalRk4Tableau>(f, i * h, h, x, w);
      plant.PostStep(x);
      norm_error = std::max(norm_error, std::abs(x.segment<4>(6).norm() - 1.0));
      dl[k] = std::max(dl[k], (momentum(x) - momentum(x0)).norm() / momentum(x0).norm());
      de[k] = std::max(de[k], std::abs(energy(x) - energy(x0)) / energy(x0));
    }
  }
  // RK4: halving h divides the error by 2^4 = 16 (measured 16.0 and 17.5).
  EXPECT_GT(dl[0] / dl[1], 12.0) << dl[0] << " " << dl[1];
  EXPECT_LT(dl[0] / dl[1], 20.0) << dl[0] << " " << dl[1];
  EXPECT_GT(de[0] / de[1], 12.0) << de[0] << " " << de[1];
  EXPECT_LT(de[0] / de[1], 20.0) << de[0] << " " << de[1];
  EXPECT_LT(dl[1], 1e-6);
  EXPECT_LT(norm_error, 1e-12);
}

/// The largest difference between the rigid body's (v', omega') and the paper model's
/// (x'', eta'') at Euler angles, rates, velocities, inputs and disturbance all of size eps.
double SmallAngleMismatch(double eps) {
  const VehicleParameters p = PaperTable1Parameters();
  const ModelOptions o;
  RotorConfig rotors;
  rotors.gyroscopic = true;  // the paper's plant always has the gyroscopic terms
  const RigidBodyModel rigid(p, o, rotors, AeroConfig{});
  const EulerRateModel paper(p, o);
  InitialCondition c;
  c.velocity = eps * Vec3(0.5, -0.8, 0.3);
  c.euler = eps * Vec3(0.7, -0.5, 0.9);
  c.euler_rates = eps * Vec3(0.3, 0.8, -0.6);
  const Vec4 u(p.mass * p.gravity * (1.0 + eps), 0.02 * eps, -0.03 * eps, 1e-3 * eps);
  Vec6 d;
  d << 0.4, -0.2, 0.1, 0.3, -0.5, 0.2;
  d *= eps;
  State xr_dot;
  EulerRateModel::State xp_dot;
  const State xr = rigid.StateFrom(c);
  rigid.Derivative(xr, rigid.PrepareInput(u), d, xr_dot);
  paper.Derivative(paper.StateFrom(c), paper.PrepareInput(u), d, xp_dot);
  // The measurement hands the controller the paper's states.
  EXPECT_TRUE(NearMax(rigid.Measure(xr).euler_rates, c.euler_rates, 1e-15));
  EXPECT_TRUE(NearMax(xr_dot.segment<3>(0), xp_dot.segment<3>(0), 1e-15));
  return std::max((xr_dot.segment<3>(3) - xp_dot.segment<3>(6)).cwiseAbs().maxCoeff(),
                  (xr_dot.segment<3>(10) - xp_dot.segment<3>(9)).cwiseAbs().maxCoeff());
}

TEST(RigidBodyModel, AgreesWithThePaperModelToSecondOrderAtSmallAngles) {
  const double e1 = SmallAngleMismatch(0.02), e2 = SmallAngleMismatch(0.01);
  EXPECT_GT(e1, 0.0);
  EXPECT_GT(e1 / e2, 3.5) << e1 << " " << e2;  // O(eps^2): ratio 4
  EXPECT_LT(e1 / e2, 4.5) << e1 << " " << e2;
}

TEST(RigidBodyModel, GyroscopicTorqueHasThePaperModelsPhysicalSigns) {
  const VehicleParameters p = PaperTable1Parameters();
  const ModelOptions o;  // PitchGyroSign::kPhysical
  RotorConfig with, without;
  without.gyroscopic = false;
  const RigidBodyModel rigid(p, o, with, AeroConfig{}), rigid0(p, o, without, AeroConfig{});
  VehicleParameters p0 = p;
  p0.rotor_inertia = 0.0;
  const EulerRateModel paper(p, o), paper0(p0, o);
  InitialCondition c;
  c.euler_rates = Vec3(0.7, -0.4, 0.0);  // at zero angles, body rates = Euler rates
  // A yaw input splits the squared speeds by +-5 rad^2/s^2 about hover: Omega = -2.7 rad/s.
  const Vec4 u(p.mass * p.gravity, 0.0, 0.0, 20.0 * p.torque_coefficient);
  State a, b;
  EulerRateModel::State pa, pb;
  rigid.Derivative(rigid.StateFrom(c), rigid.PrepareInput(u), Vec6::Zero(), a);
  rigid0.Derivative(rigid0.StateFrom(c), rigid0.PrepareInput(u), Vec6::Zero(), b);
  paper.Derivative(paper.StateFrom(c), paper.PrepareInput(u), Vec6::Zero(), pa);
  paper0.Derivative(paper0.StateFrom(c), paper0.PrepareInput(u), Vec6::Zero(), pb);
  const Vec3 gyro_rigid = a.segment<3>(10) - b.segment<3>(10);
  const Vec3 gyro_paper = pa.segment<3>(9) - pb.segment<3>(9);
  ASSERT_GT(gyro_paper.cwiseAbs().maxCoeff(), 1.0);  // a real effect [rad/s^2]
  EXPECT_TRUE(NearMax(gyro_rigid, gyro_paper, 1e-9 * gyro_paper.norm()));
}

TEST(RotorDynamics, FirstOrderRotorReaches63PercentAtTheTimeConstant) {
  const VehicleParameters p = SimulinkMamboParameters();
  RotorConfig rotors;
  rotors.dynamics = RotorDynamics::kFirstOrder;
  rotors.time_constant = 0.04;
  const RigidBodyModel plant(p, ModelOptions{}, rotors, AeroConfig{});
  const double w_cmd = 1500.0;  // [rad/s]
  const Vec4 u = plant.mixer().InputsFromSquaredSpeeds(Vec4::Constant(w_cmd * w_cmd));
  const RigidBodyModel::Input in = plant.PrepareInput(u);
  ASSERT_TRUE(NearMax(in.commanded_speeds, Vec4::Constant(w_cmd), 1e-9));
  InitialCondition c;
  c.rotor_speeds = Vec4::Zero();
  const State x =
      Fly(plant, plant.StateFrom(c), in, rotors.time_constant, rotors.time_constant / 100);
  EXPECT_TRUE(NearMax(x.segment<4>(13) / w_cmd, Vec4::Constant(1.0 - std::exp(-1.0)), 1e-10));
}

TEST(RotorDynamics, CommandsAreClippedToTheSpeedLimitsAndFlagged) {
  const VehicleParameters p = SimulinkMamboParameters();
  const RotorConfig rotors = RotorPresetOf("mambo");
  const RigidBodyModel plant(p, ModelOptions{}, rotors, AeroConfig{});
  // Full thrust beyond the top speed: every rotor at speed_max.
  RigidBodyModel::Input in =
      plant.PrepareInput(Vec4(4.0 * p.thrust_coefficient * 3000 * 3000, 0, 0, 0));
  EXPECT_TRUE(NearMax(in.commanded_speeds, Vec4::Constant(rotors.speed_max), 0.0));
  for (bool s : in.saturated) EXPECT_TRUE(s);
  // No thrust: every rotor idles at speed_min.
  in = plant.PrepareInput(Vec4::Zero());
  EXPECT_TRUE(NearMax(in.commanded_speeds, Vec4::Constant(rotors.speed_min), 0.0));
  for (bool s : in.saturated) EXPECT_TRUE(s);
  // A roll command at hover thrust that drives rotor 3 below idle, rotor 1 within range.
  const double hover = p.mass * p.gravity;
  in = plant.PrepareInput(Vec4(hover, 0.5 * hover, 0, 0));
  EXPECT_FALSE(in.saturated[0]);
  EXPECT_FALSE(in.saturated[1]);
  EXPECT_TRUE(in.saturated[2]);
  EXPECT_EQ(in.commanded_speeds[2], rotors.speed_min);
  // The lagging speeds stay within the limits while they follow a clipped command.
  const State x = Fly(plant, plant.StateFrom(InitialCondition{}), in, 0.2, 0.001);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(x[13 + i], rotors.speed_min);
    EXPECT_LE(x[13 + i], rotors.speed_max);
  }
  // Rotor 3 decays from hover towards idle: 4 tau later, e^-4 of the way is left.
  const double w3 = rotors.speed_min + (plant.HoverSpeeds()[2] - rotors.speed_min) * std::exp(-4.0);
  EXPECT_NEAR(x[15], w3, 1e-6 * rotors.speed_max);
}

TEST(RigidBodyModel, HoverIsAnEquilibriumForEveryPreset) {
  for (const char* name : {"paper", "mambo", "crazyflie"}) {
    const VehicleParameters p = *VehicleParametersPreset(name);
    const RigidBodyModel plant(p, ModelOptions{}, RotorPresetOf(name), AeroPresetOf(name));
    const State x = plant.StateFrom(InitialCondition{});
    const RigidBodyModel::Input in = plant.PrepareInput(Vec4(p.mass * p.gravity, 0, 0, 0));
    for (bool s : in.saturated) EXPECT_FALSE(s) << name;
    State xdot;
    plant.Derivative(x, in, Vec6::Zero(), xdot);
    EXPECT_TRUE(NearMax(xdot.segment<3>(3), Vec3::Zero(), 1e-12)) << name;  // [m/s^2]
    EXPECT_TRUE(NearMax(xdot.segment<7>(6), Eigen::Matrix<double, 7, 1>::Zero(), 1e-12))
        << name;                                                            // q', omega'
    EXPECT_TRUE(NearMax(xdot.segment<4>(13), Vec4::Zero(), 1e-9)) << name;  // [rad/s^2]
  }
}

TEST(RigidBodyModel, DragActsOnTheAirRelativeVelocity) {
  const VehicleParameters p = CrazyflieParameters();
  AeroConfig aero = AeroPresetOf("crazyflie");
  aero.body_drag = Vec3(0.01, 0.02, 0.03);
  const RigidBodyModel plant(p, ModelOptions{}, RotorConfig{}, aero);
  const double hover = p.mass * p.gravity;
  RigidBodyModel::Input in = plant.PrepareInput(Vec4(hover, 0, 0, 0));
  InitialCondition c;
  c.euler = Vec3(0.0, 0.0, 0.7);  // level, yawed: body drag along body axes
  State still = plant.StateFrom(c), xdot0, xdot;
  plant.Derivative(still, in, Vec6::Zero(), xdot0);
  // Flying with the wind is hovering in still air.
  c.velocity = Vec3(2.0, -1.0, 0.5);
  in.wind = c.velocity;
  plant.Derivative(plant.StateFrom(c), in, Vec6::Zero(), xdot);
  EXPECT_TRUE(NearMax(xdot.tail<14>(), xdot0.tail<14>(), 1e-12));
  // Still air, level and unyawed, moving along x at 1 m/s: rotor drag 4 w k_d plus body drag
  // 0.01 N s/m oppose the motion (RotorPy's F_i = -w_i diag(k_d, k_d, k_z) v_hub).
  c = InitialCondition{};
  c.velocity = Vec3(1.0, 0.0, 0.0);
  in.wind.setZero();
  plant.Derivative(plant.StateFrom(c), in, Vec6::Zero(), xdot);
  const double w = plant.HoverSpeeds()[0];
  EXPECT_NEAR(xdot[3], -(4.0 * w * aero.rotor_drag_xy + 0.01) / p.mass, 1e-12);
  EXPECT_NEAR(xdot[4], 0.0, 1e-12);
  // The hubs all sit in the plane of the centre of mass: no drag torque from a translation.
  EXPECT_TRUE(NearMax(xdot.segment<3>(10), Vec3::Zero(), 1e-9));
  // A yaw rate drags each hub sideways: a yaw-damping torque -4 w k_d l^2 r / I_z.
  c = InitialCondition{};
  c.body_rates = Vec3(0.0, 0.0, 2.0);
  plant.Derivative(plant.StateFrom(c), in, Vec6::Zero(), xdot);
  EXPECT_NEAR(xdot[12],
              -4.0 * w * aero.rotor_drag_xy * p.arm_length * p.arm_length * 2.0 / p.inertia_z,
              1e-9);
}

TEST(RigidBodyModel, DisturbanceEntersAsAccelerationOrGeneralizedForce) {
  VehicleParameters p = AsymmetricVehicle();
  ModelOptions o;
  const RigidBodyModel accel(p, o, RotorConfig{}, AeroConfig{});
  o.disturbance_mode = DisturbanceMode::kGeneralizedForce;
  const RigidBodyModel force(p, o, RotorConfig{}, AeroConfig{});
  const State x = accel.StateFrom(InitialCondition{});
  const RigidBodyModel::Input in = accel.PrepareInput(Vec4(p.mass * p.gravity, 0, 0, 0));
  Vec6 d;
  d << 0.5, -0.3, 0.2, 1e-4, -2e-4, 3e-4;
  State a0, a, f;
  accel.Derivative(x, in, Vec6::Zero(), a0);
  accel.Derivative(x, in, d, a);
  force.Derivative(x, in, d, f);
  EXPECT_TRUE(NearMax(
      Vec6((Vec6() << a.segment<3>(3) - a0.segment<3>(3), a.segment<3>(10) - a0.segment<3>(10))
               .finished()),
      d, 1e-12));
  EXPECT_TRUE(NearMax(Vec3(f.segment<3>(3) - a0.segment<3>(3)), Vec3(d.head<3>() / p.mass), 1e-12));
  // J omega' = d_tau: the full inertia matrix, products included.
  EXPECT_TRUE(NearMax(Vec3(p.InertiaMatrix() * (f.segment<3>(10) - a0.segment<3>(10))),
                      Vec3(d.tail<3>()), 1e-15));
}

TEST(RigidBodyModel, MeasureRoundTripsTheInitialCondition) {
  const RigidBodyModel plant(AsymmetricVehicle(), ModelOptions{}, RotorConfig{}, AeroConfig{});
  InitialCondition c;
  c.position = Vec3(1.0, -2.0, 3.0);
  c.velocity = Vec3(0.5, 0.25, -0.75);
  c.euler = Vec3(0.4, -0.6, 2.5);
  c.euler_rates = Vec3(0.3, -1.2, 0.7);
  const State x = plant.StateFrom(c);
  EXPECT_NEAR(x.segment<4>(6).norm(), 1.0, 1e-15);
  const VehicleMeasurement m = plant.Measure(x);
  EXPECT_TRUE(NearMax(m.position, c.position, 0.0));
  EXPECT_TRUE(NearMax(m.velocity, c.velocity, 0.0));
  EXPECT_TRUE(NearMax(m.euler, c.euler, 1e-14));
  EXPECT_TRUE(NearMax(m.euler_rates, c.euler_rates, 1e-14));
  EXPECT_NEAR(m.trig.sin_theta, std::sin(m.euler[1]), 0.0);
  // The Euler rates are those of the quaternion's motion: central difference of the angles
  // along q' (independent of W(eta)^-1), O(h^2).
  State xdot;
  plant.Derivative(x, plant.PrepareInput(Vec4::Zero()), Vec6::Zero(), xdot);
  const double h = 1e-5;
  State plus = x + h * xdot, minus = x - h * xdot;
  plant.PostStep(plus);
  plant.PostStep(minus);
  const Vec3 rates = (plant.Measure(plus).euler - plant.Measure(minus).euler) / (2 * h);
  EXPECT_TRUE(NearMax(rates, c.euler_rates, 1e-8));
  // Body rates and rotor speeds given directly.
  c.body_rates = Vec3(-1.0, 2.0, 0.5);
  c.rotor_speeds = Vec4(1, 2, 3, 4);
  const State y = plant.StateFrom(c);
  EXPECT_TRUE(NearMax(y.segment<3>(10), *c.body_rates, 0.0));
  EXPECT_TRUE(NearMax(y.segment<4>(13), *c.rotor_speeds, 0.0));
  EXPECT_TRUE(
      NearMax(plant.StateFrom(InitialCondition{}).segment<4>(13), plant.HoverSpeeds(), 0.0));
}

TEST(RigidBodyModel, CheckFindsTiltFromTheQuaternion) {
  const RigidBodyModel plant(PaperTable1Parameters(), ModelOptions{}, RotorConfig{}, AeroConfig{});
  const DivergenceLimits limits;
  InitialCondition c;
  c.euler = Vec3(1.5, 0.2, 3.0);
  EXPECT_FALSE(RigidBodyModel::Check(plant.StateFrom(c), limits).diverged());
  c.euler = Vec3(1.7, 0.2, 3.0);  // 97 degrees of roll
  Divergence d = RigidBodyModel::Check(plant.StateFrom(c), limits);
  EXPECT_EQ(d.reason, DivergenceReason::kAttitudeLimit);
  EXPECT_EQ(d.quantity, "phi");
  EXPECT_NEAR(d.value, 1.7, 1e-12);
  DivergenceLimits tight;
  tight.max_tilt = 0.5;
  c.euler = Vec3(0.1, -0.6, 0.0);
  d = RigidBodyModel::Check(plant.StateFrom(c), tight);
  EXPECT_EQ(d.quantity, "theta");
  EXPECT_NEAR(d.value, -0.6, 1e-12);
  State x = plant.StateFrom(InitialCondition{});
  x[11] = std::nan("");
  EXPECT_EQ(RigidBodyModel::Check(x, limits).quantity, "q");
  x = plant.StateFrom(InitialCondition{});
  x[2] = -101.0;
  EXPECT_EQ(RigidBodyModel::Check(x, limits).reason, DivergenceReason::kPositionLimit);
}

TEST(RigidBodyModel, LogsActualRotorSpeedsBodyRatesAndTheQuaternion) {
  const VehicleParameters p = SimulinkMamboParameters();
  RotorConfig lag;
  lag.dynamics = RotorDynamics::kFirstOrder;
  const RigidBodyModel ideal(p, ModelOptions{}, RotorConfig{}, AeroConfig{});
  const RigidBodyModel lagging(p, ModelOptions{}, lag, AeroConfig{});
  InitialCondition c;
  c.euler = Vec3(0.2, 0.1, -0.3);
  c.body_rates = Vec3(0.1, 0.2, 0.3);
  c.rotor_speeds = Vec4(1000, 1100, 1200, 1300);
  const RigidBodyModel::Input in = ideal.PrepareInput(Vec4(p.mass * p.gravity, 0, 0, 0));
  LogRow row;
  ideal.LogTo(ideal.StateFrom(c), in, row);
  EXPECT_EQ(row.rotor_speeds[2], in.commanded_speeds[2]);
  EXPECT_EQ(row.euler_rates[1], 0.2);
  const State x = lagging.StateFrom(c);
  lagging.LogTo(x, in, row);
  EXPECT_EQ(row.rotor_speeds[3], 1300.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(row.plant[i], x[6 + i]);
}

template <class Config>
void ExpectRejected(const Config& config, const std::string& field, const std::string& value,
                    const std::string& allowed) {
  try {
    config.Validate();
    FAIL() << "accepted an invalid " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_EQ(e.value(), value);
    EXPECT_NE(e.allowed().find(allowed), std::string::npos) << e.what();
  }
}

TEST(RotorConfig, RejectsOutOfDomainValuesNamingFieldValueAndRange) {
  EXPECT_NO_THROW(RotorConfig{}.Validate());
  EXPECT_TRUE(RotorConfig{}.is_default());
  RotorConfig r;
  r.time_constant = -1;
  ExpectRejected(r, "rotors.time_constant", "-1", "finite and > 0");
  r = {};
  r.time_constant = INFINITY;
  ExpectRejected(r, "rotors.time_constant", "inf", "finite and > 0");
  r = {};
  r.speed_min = -10;
  ExpectRejected(r, "rotors.speed_min", "-10", "finite and >= 0");
  r = {};
  r.speed_min = 300;
  r.speed_max = 300;
  ExpectRejected(r, "rotors.speed_max", "300", "> rotors.speed_min = 300");
  r.speed_max = 200;
  ExpectRejected(r, "rotors.speed_max", "200", "> rotors.speed_min = 300");
  r.speed_max = std::nan("");
  ExpectRejected(r, "rotors.speed_max", "nan", "> rotors.speed_min = 300");
  r = {};
  r.gyroscopic = false;
  EXPECT_FALSE(r.is_default());
  AeroConfig a;
  EXPECT_TRUE(a.is_default());
  EXPECT_NO_THROW(a.Validate());
  a.body_drag[1] = -0.5;
  ExpectRejected(a, "aero.body_drag[1]", "-0.5", "finite and >= 0");
  a = {};
  a.rotor_drag_xy = std::nan("");
  ExpectRejected(a, "aero.rotor_drag_xy", "nan", "finite and >= 0");
  a = {};
  a.rotor_drag_z = -1e-6;
  ExpectRejected(a, "aero.rotor_drag_z", "-1e-06", "finite and >= 0");
  a.rotor_drag_z = 1e-6;
  EXPECT_FALSE(a.is_default());
  // The plant validates its settings.
  r = {};
  r.time_constant = 0;
  EXPECT_THROW(RigidBodyModel(PaperTable1Parameters(), ModelOptions{}, r, AeroConfig{}),
               ValidationError);
}

TEST(RotorConfig, InertiaMustBePositiveDefinite) {
  EXPECT_NO_THROW(AsymmetricVehicle().Validate());
  VehicleParameters p;
  p.inertia_xy = 1e-4;  // |I_xy| > sqrt(I_x I_y) = 6.4e-5 kg m^2
  ExpectRejected(p, "vehicle.inertia_xy", "1e-04", "positive definite");
  p = {};
  p.inertia_yz = -9e-5;  // sqrt(I_y I_z) = 8.5e-5 kg m^2
  ExpectRejected(p, "vehicle.inertia_yz", "-9e-05", "positive definite");
  p = {};
  p.inertia_xz = INFINITY;
  ExpectRejected(p, "vehicle.inertia_xz", "inf", "finite");
  // Every 2x2 minor positive, the determinant not: 1 - 2 0.9^3 - 3 0.81 < 0 in units of I^3.
  p = {};
  p.inertia_x = p.inertia_y = p.inertia_z = 1e-4;
  p.inertia_xy = p.inertia_xz = 0.9e-4;
  p.inertia_yz = -0.9e-4;
  ExpectRejected(p, "vehicle.inertia_yz", "-9e-05", "positive definite");
}

TEST(RotorConfig, PresetsFollowTheirSources) {
  EXPECT_TRUE(RotorPresetOf("paper").is_default());
  EXPECT_TRUE(AeroPresetOf("mambo").is_default());
  const RotorConfig mambo = RotorPresetOf("mambo");
  EXPECT_EQ(mambo.dynamics, RotorDynamics::kFirstOrder);
  EXPECT_NEAR(mambo.speed_min, 372.03, 0.01);   // sqrt(13840.8 * 10) rad/s
  EXPECT_NEAR(mambo.speed_max, 2630.66, 0.01);  // sqrt(13840.8 * 500) rad/s
  const RotorConfig cf = RotorPresetOf("crazyflie");
  EXPECT_EQ(cf.time_constant, 0.072);
  EXPECT_EQ(cf.speed_max, 2500.0);
  EXPECT_EQ(AeroPresetOf("crazyflie").rotor_drag_xy, 1.03e-6);
  EXPECT_NO_THROW(mambo.Validate());
  EXPECT_NO_THROW(cf.Validate());
  // "mambo" is the Simulink Mambo vehicle, field for field.
  const VehicleParameters a = *VehicleParametersPreset("mambo"), b = SimulinkMamboParameters();
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia_y, b.inertia_y);
  EXPECT_EQ(a.thrust_coefficient, b.thrust_coefficient);
  EXPECT_EQ(a.rotor_inertia, b.rotor_inertia);
  const VehicleParameters c = *VehicleParametersPreset("crazyflie");
  EXPECT_EQ(c.mass, 0.03);
  EXPECT_EQ(c.inertia_z, 2.89e-5);
  EXPECT_EQ(c.thrust_coefficient, 2.3e-8);
  // Each preset hovers within its rotors' range.
  for (const char* name : {"mambo", "crazyflie"}) {
    const RigidBodyModel plant(*VehicleParametersPreset(name), ModelOptions{}, RotorPresetOf(name),
                               AeroPresetOf(name));
    const RotorConfig r = RotorPresetOf(name);
    EXPECT_GT(plant.HoverSpeeds().minCoeff(), r.speed_min) << name;
    EXPECT_LT(plant.HoverSpeeds().maxCoeff(), 0.8 * r.speed_max) << name;
  }
}

}  // namespace
}  // namespace quadsmc
