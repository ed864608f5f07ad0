// Issue 6: the optimised step loop (trigonometry shared between controller and plant, hoisted
// disturbance and yaw trigonometry, compile-time reaching law, online metrics) gives the same
// results bit for bit as the straightforward pre-optimisation code kept in reference_sim.cpp.
// Only the spectral share's FFT changed its rounding: it is compared with a stated tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "golden_cases.hpp"
#include "golden_value.hpp"
#include "libm_fingerprint.hpp"
#include "quadsmc/disturbance/disturbance.hpp"
#include "quadsmc/model/euler_rate_model.hpp"
#include "reference_sim.hpp"

namespace quadsmc::perf_testing {
#include "golden_values.inc"
}  // namespace quadsmc::perf_testing

namespace quadsmc {
namespace {

using perf_testing::GoldenCase;
using perf_testing::GoldenCases;
using perf_testing::HfShares;
using perf_testing::RunChecksum;

// The spectral share is a ratio of sums of |X_k|^2 over ~N/2 bins of an FFT of length N <= 2^16;
// each |X_k|^2 carries a relative rounding error of order log2(N) * eps ~ 4e-15 in either FFT, so
// two FFTs agree to a few 1e-14 on the share; 1e-12 leaves two orders of margin and is still far
// below any difference a reader of the metric could see (it is printed with 4 digits).
constexpr double kHfShareTolerance = 1e-12;

std::mt19937_64& Rng() {
  static std::mt19937_64 rng(20240606);  // seeded: every failure reproduces
  return rng;
}
double Uniform(double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(Rng());
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult SameLogs(const RunResult& a, const RunResult& b) {
  if (a.log.size() != b.log.size())
    return ::testing::AssertionFailure() << "log sizes " << a.log.size() << " vs " << b.log.size();
  std::vector<double> fa(kLogColumnCount), fb(kLogColumnCount);
  for (std::size_t k = 0; k < a.log.size(); ++k) {
    FlattenLogRow(a.log[k], fa.data());
    FlattenLogRow(b.log[k], fb.data());
    for (int c = 0; c < kLogColumnCount; ++c)
      if (!SameBits(fa[c], fb[c]))
        return ::testing::AssertionFailure() << "row " << k << " column " << LogColumnNames()[c]
                                             << ": " << fa[c] << " vs " << fb[c];
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult SameMetrics(const Metrics& a, const Metrics& b) {
  if (a.windows.size() != b.windows.size()) return ::testing::AssertionFailure() << "windows";
  for (std::size_t w = 0; w < a.windows.size(); ++w) {
    const WindowMetrics &x = a.windows[w], &y = b.windows[w];
    const std::string at = " in window " + x.window.name;
    if (x.samples != y.samples || !SameBits(x.covered_until, y.covered_until))
      return ::testing::AssertionFailure() << "samples" << at;
    for (int i = 0; i < 6; ++i) {
      const AxisMetrics &p = x.axes[i], &q = y.axes[i];
      if (!SameBits(p.rmse, q.rmse) || !SameBits(p.iae, q.iae) || !SameBits(p.itae, q.itae) ||
          !SameBits(p.max_abs, q.max_abs))
        return ::testing::AssertionFailure() << "axis " << kAxisNames[i] << at;
    }
    for (int i = 0; i < 4; ++i) {
      const InputMetrics &p = x.inputs[i], &q = y.inputs[i];
      if (!SameBits(p.effort, q.effort) ||
          !SameBits(p.total_variation_rate, q.total_variation_rate))
        return ::testing::AssertionFailure() << "input u" << i + 1 << at;
      if (!(std::abs(p.hf_power_share - q.hf_power_share) <= kHfShareTolerance))
        return ::testing::AssertionFailure() << "hf share of u" << i + 1 << at << ": "
                                             << p.hf_power_share << " vs " << q.hf_power_share;
    }
  }
  const StepMetrics &s = a.z_step, &r = b.z_step;
  if (s.applicable != r.applicable || s.settled != r.settled ||
      !SameBits(s.settling_time, r.settling_time) ||
      !SameBits(s.overshoot_percent, r.overshoot_percent))
    return ::testing::AssertionFailure() << "z step";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult SameRun(const RunResult& a, const RunResult& b) {
  if (a.status != b.status || a.reason != b.reason || !SameBits(a.end_time, b.end_time) ||
      a.steps != b.steps || a.detail != b.detail)
    return ::testing::AssertionFailure() << a.Describe() << " vs " << b.Describe();
  if (auto r = SameLogs(a, b); !r) return r;
  return SameMetrics(a.metrics, b.metrics);
}

RunResult Optimised(const SimulationConfig& s, const ControllerConfig& c) {
  Simulation sim(s, c);
  return sim.Run();
}

TEST(Equivalence, EveryGoldenCaseMatchesTheReferenceImplementation) {
  for (const GoldenCase& c : GoldenCases()) {
    const RunResult fast = Optimised(c.sim, c.controller);
    const RunResult ref = reference::Run(c.sim, c.controller);
    EXPECT_TRUE(SameRun(fast, ref)) << c.name;
  }
}

TEST(Equivalence, GoldenChecksumsOfThePreOptimisationCore) {
  if (perf_testing::LibmFingerprint() != perf_testing::kGoldenLibmFingerprint)
    GTEST_SKIP() << "this C library's sin/cos/exp/atan differ from the generating machine's: "
                    "golden checksums do not apply (the reference comparison still runs)";
  const std::vector<GoldenCase> cases = GoldenCases();
  ASSERT_EQ(cases.size(), perf_testing::kGoldenValues.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const perf_testing::GoldenValue& g = perf_testing::kGoldenValues[i];
    ASSERT_EQ(cases[i].name, g.name);
    const RunResult r = Optimised(cases[i].sim, cases[i].controller);
    EXPECT_EQ(RunChecksum(r), g.checksum) << g.name;
    const std::vector<double> hf = HfShares(r);
    ASSERT_EQ(hf.size(), g.hf_shares.size()) << g.name;
    for (std::size_t j = 0; j < hf.size(); ++j)
      EXPECT_NEAR(hf[j], g.hf_shares[j], kHfShareTolerance) << g.name << " share " << j;
  }
}

TEST(Equivalence, UnitCasesMatchTheReferenceImplementation) {
  const VehicleParameters p = PaperTable1Parameters();
  for (const perf_testing::ModelCase& mc : perf_testing::ModelCases()) {
    const EulerRateModel fast(p, mc.options);
    const reference::Model ref(p, mc.options);
    for (const perf_testing::ModelSample& m : perf_testing::ModelSamples()) {
      EulerRateModel::State a, c;
      fast.Derivative(m.x, fast.PrepareInput(m.u), m.disturbance, a);
      ref.Derivative(m.x, ref.PrepareInput(m.u), m.disturbance, c);
      ASSERT_EQ(0, std::memcmp(a.data(), c.data(), sizeof(double) * 12)) << mc.name;
    }
  }
  for (const ControllerConfig& config : perf_testing::ControllerCases()) {
    CascadeController fast(config, p, 0.9);
    reference::Controller ref(config, p, 0.9);
    for (const perf_testing::ControllerSample& s : perf_testing::ControllerSamples()) {
      ControlOutput a, r;
      fast.SampledStep(s.t, 0.005, s.m, s.ref, a);
      ref.SampledStep(s.t, 0.005, s.m, s.ref, r);
      perf_testing::Fnv1a ha, hr;
      perf_testing::HashControlOutput(ha, a);
      perf_testing::HashControlOutput(hr, r);
      ASSERT_EQ(ha.value(), hr.value()) << config.name << " t " << s.t;
    }
  }
  for (const perf_testing::DisturbanceCase& dc : perf_testing::DisturbanceCases()) {
    const DisturbanceEvaluator fast(dc.spec);
    for (double t : perf_testing::DisturbanceTimes()) {
      const Vec6 a = fast.Evaluate(t), c = reference::EvaluateDisturbance(dc.spec, t);
      ASSERT_EQ(0, std::memcmp(a.data(), c.data(), sizeof(double) * 6)) << dc.name << " " << t;
    }
  }
}

TEST(Equivalence, UnitGoldenChecksums) {
  if (perf_testing::LibmFingerprint() != perf_testing::kGoldenLibmFingerprint)
    GTEST_SKIP() << "libm differs from the generating machine's";
  const std::vector<perf_testing::UnitChecksum> got = perf_testing::UnitChecksums();
  ASSERT_EQ(got.size(), perf_testing::kGoldenUnitChecksums.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].name, perf_testing::kGoldenUnitChecksums[i].name);
    EXPECT_EQ(got[i].checksum, perf_testing::kGoldenUnitChecksums[i].checksum) << got[i].name;
  }
}

TEST(Equivalence, RandomisedScenariosMatchTheReferenceImplementation) {
  // Seeded draws of plant, gains, initial state, disturbance and reference around the paper's.
  for (int draw = 0; draw < 24; ++draw) {
    SimulationConfig s;
    s.duration = 8.0;
    s.plant.mass *= Uniform(0.8, 1.2);
    s.plant.inertia_x *= Uniform(0.8, 1.2);
    s.plant.inertia_z *= Uniform(0.8, 1.2);
    s.plant.rotor_inertia *= Uniform(0.5, 1.5);
    s.initial.position = Vec3(Uniform(-0.5, 0.5), Uniform(-0.5, 0.5), Uniform(0, 0.5));
    s.initial.euler = Vec3(Uniform(-0.2, 0.2), Uniform(-0.2, 0.2), Uniform(-1, 1));
    s.initial.euler_rates = Vec3(Uniform(-0.5, 0.5), Uniform(-0.5, 0.5), Uniform(-0.5, 0.5));
    s.disturbance = PaperDisturbance(draw % 2 == 1, Uniform(0.0, 4.0));
    s.disturbance.scale = Uniform(-2, 2);
    if (draw % 3 == 1) s.reference = HelixReference{Vec3(0, 0, 1), 1.0, 0.8, 0.05, 0.3, 0.2};
    if (draw % 3 == 2) s.reference = FigureEightReference{Vec3(0, 0, 1), 1.5, 1.0, 0.7, -0.3};
    s.integrator = draw % 4 == 3 ? IntegratorKind::kRk4 : IntegratorKind::kOde3;
    s.timing = draw % 5 == 4 ? ControllerTiming::kContinuous : ControllerTiming::kSampled;
    ControllerConfig c = draw % 6 == 0 ? SosmcTable2() : AsosmcTable2();
    for (int i = 0; i < kNumAxes; ++i) {
      c.surface_slope[i] *= Uniform(0.7, 1.3);
      c.alpha[i] *= Uniform(0.7, 1.3);
      c.beta[i] *= Uniform(0.7, 1.3);
      c.gamma[i] *= Uniform(0.7, 1.3);
    }
    const RunResult fast = Optimised(s, c), ref = reference::Run(s, c);
    EXPECT_TRUE(SameRun(fast, ref)) << "draw " << draw;
    const GoldenCase named = GoldenCases()[60 + static_cast<std::size_t>(draw)];
    EXPECT_EQ(RunChecksum(fast), RunChecksum(Optimised(named.sim, named.controller))) << named.name;
  }
}

TEST(Equivalence, TheComparisonSeesAOneUlpChange) {
  // Not vacuous: one ulp of plant mass changes the log and the checksum.
  const GoldenCase c = GoldenCases().front();
  SimulationConfig perturbed = c.sim;
  perturbed.plant.mass = std::nextafter(perturbed.plant.mass, 1.0);
  const RunResult a = Optimised(c.sim, c.controller), b = Optimised(perturbed, c.controller);
  EXPECT_FALSE(SameLogs(a, b));
  EXPECT_NE(RunChecksum(a), RunChecksum(b));
}

TEST(Equivalence, ModelRightHandSideWithSharedTrigMatchesTheReference) {
  for (const ModelOptions& o : [] {
         std::vector<ModelOptions> v(3);
         v[1].disturbance_mode = DisturbanceMode::kGeneralizedForce;
         v[1].pitch_gyro = PitchGyroSign::kPaperLiteral;
         v[2].gravity = GravitySign::kPaperLiteral;
         v[2].yaw_drag = YawDragForm::kWithArm;
         v[2].mixer.pattern = MixerPattern::kBouabdallah;
         return v;
       }()) {
    const VehicleParameters p = PaperTable1Parameters();
    const EulerRateModel fast(p, o);
    const reference::Model ref(p, o);
    for (int i = 0; i < 2000; ++i) {
      EulerRateModel::State x;
      for (int j = 0; j < 12; ++j) x[j] = Uniform(-2, 2);
      const Vec4 u(Uniform(0, 1.5), Uniform(-0.01, 0.01), Uniform(-0.01, 0.01),
                   Uniform(-1e-4, 1e-4));
      Vec6 d;
      for (int j = 0; j < 6; ++j) d[j] = Uniform(-1, 1);
      EulerRateModel::State a, b, c;
      fast.Derivative(x, EulerRateModel::TrigOf(x), fast.PrepareInput(u), d, a);
      fast.Derivative(x, fast.PrepareInput(u), d, b);
      ref.Derivative(x, ref.PrepareInput(u), d, c);
      ASSERT_EQ(0, std::memcmp(a.data(), c.data(), sizeof(double) * 12)) << i;
      ASSERT_EQ(0, std::memcmp(b.data(), c.data(), sizeof(double) * 12)) << i;
    }
  }
}

TEST(Equivalence, ControllerWithSharedTrigMatchesTheReference) {
  const VehicleParameters p = PaperTable1Parameters();
  std::vector<ControllerConfig> configs = {CsmcTable2(), SosmcTable2(), AsosmcTable2()};
  ControllerConfig c = AsosmcTable2();
  c.thrust_angles = ThrustAngles::kDesired;
  c.angle_limits = AngleLimitMode::kSaturate;
  c.max_desired_tilt = 0.2;
  c.desired_derivative = DesiredAngleDerivative::kCommandFilter;
  configs.push_back(c);
  c = AsosmcTable2();
  c.thrust_angles = ThrustAngles::kNorm;
  c.error_term = EquivalentErrorTerm::kPaperLiteral;
  c.mu_shape = {1.5, 0.7};
  configs.push_back(c);
  for (const ControllerConfig& config : configs) {
    CascadeController fast(config, p, 0.9), fast_public(config, p, 0.9);
    reference::Controller ref(config, p, 0.9);
    for (int i = 0; i < 500; ++i) {
      const double t = 0.005 * i;
      VehicleMeasurement m;
      m.position = Vec3(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 2));
      m.velocity = Vec3(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
      m.euler = Vec3(Uniform(-0.5, 0.5), Uniform(-0.5, 0.5), Uniform(-4, 4));
      m.euler_rates = Vec3(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
      ReferenceSample rs = SampleReference(PaperTrajectory{}, t);
      rs.yaw = i % 5 == 0 ? 0.0 : i % 5 == 1 ? -0.0 : Uniform(-1, 1);  // zero yaw: a fast path
      rs.yaw_rate = Uniform(-0.1, 0.1);
      ControllerTrig trig;
      trig.attitude = EulerTrigOf(m.euler[0], m.euler[1], m.euler[2]);
      trig.cos_yaw_d = std::cos(rs.yaw);
      trig.sin_yaw_d = std::sin(rs.yaw);
      ControlOutput a, b, r;
      fast.SampledStep(t, 0.005, m, trig, rs, a);
      fast_public.SampledStep(t, 0.005, m, rs, b);
      ref.SampledStep(t, 0.005, m, rs, r);
      for (const ControlOutput* o : {&a, &b}) {
        ASSERT_EQ(0, std::memcmp(o->u.data(), r.u.data(), sizeof(double) * 4))
            << config.name << " " << i;
        ASSERT_EQ(0,
                  std::memcmp(o->integral_rate.data(), r.integral_rate.data(), sizeof(double) * 6));
        ASSERT_EQ(0, std::memcmp(&o->telemetry, &r.telemetry, sizeof(ControllerTelemetry)));
      }
    }
  }
}

TEST(Equivalence, DisturbanceEvaluatorMatchesTheSpec) {
  std::vector<DisturbanceSpec> specs = {PaperDisturbance(), PaperDisturbance(true, 3.0), {}};
  DisturbanceSpec mixed = PaperDisturbance(false, 1.0);
  mixed.scale = -0.7;
  mixed.components.push_back({kY, DisturbanceShape::kStep, -0.6, 1.0, 0.0, 2.0, 3.0, false});
  mixed.components.push_back(
      {kRoll, DisturbanceShape::kSinusoid, 0.1, kPi, 0.5 * kPi, 2.5, 4.0, true});
  mixed.components.push_back(
      {kRoll, DisturbanceShape::kSinusoid, 0.3, kPi, 0.5 * kPi, 1.0, 9.0, false});
  specs.push_back(mixed);
  DisturbanceSpec many;  // more distinct waves than the evaluator shares
  for (int i = 0; i < 40; ++i)
    many.components.push_back({static_cast<Axis>(i % 6), DisturbanceShape::kSinusoid, 0.01 * i,
                               0.1 * i, 0.05 * i, 0.02 * i, 50.0, i % 2 == 0});
  specs.push_back(many);
  for (const DisturbanceSpec& spec : specs) {
    const DisturbanceEvaluator fast(spec);
    for (int i = 0; i <= 4000; ++i) {
      const double t = i % 7 == 0 ? Uniform(0, 10) : 0.0025 * i;
      const Vec6 a = fast.Evaluate(t), b = spec.Evaluate(t),
                 c = reference::EvaluateDisturbance(spec, t);
      ASSERT_EQ(0, std::memcmp(a.data(), c.data(), sizeof(double) * 6)) << t;
      ASSERT_EQ(0, std::memcmp(b.data(), c.data(), sizeof(double) * 6)) << t;
    }
  }
}

}  // namespace
}  // namespace quadsmc
