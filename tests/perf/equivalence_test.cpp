// The optimised core against golden values of the core before it (golden_values.inc): every
// golden case's run (status, end time, every logged value, every metric) by checksum and its
// spectral shares by value within kHfShareTolerance (the FFT changed its rounding); the model's
// right-hand side, the controller and the disturbance evaluator on fixed seeded inputs by
// checksum. Where the core offers two paths to one result (trigonometry shared between plant and
// controller or computed by each; the precomputed disturbance evaluator or the spec's own loop),
// the two agree bit for bit.
//
// The goldens hold only for the libm of the generating machine and skip elsewhere. There the
// physics is still checked, on any libm, by the path-agreement tests below and by the property
// tests of tests/core: hover is an equilibrium and every right-hand-side term has its docs/model.md
// §2 sign (model_test), Eq. 4 inverts Eq. 3 and the closed-loop sliding dynamics equal the reaching
// law (control_test), each integrator shows its order under step halving (integration_order_test),
// the references' derivatives match central differences and the metrics of known signals their
// closed forms (reference_disturbance_metrics_test), and the paper's flights track and the
// docs/model.md §12 variants diverge (simulation_test).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "golden_cases.hpp"
#include "golden_value.hpp"
#include "libm_fingerprint.hpp"

namespace quadsmc::perf_testing {
#include "golden_values.inc"
}  // namespace quadsmc::perf_testing

namespace quadsmc {
namespace {

using namespace perf_testing;

constexpr const char* kOtherLibm =
    "this math layer's sin/cos/exp/atan (another SLEEF) differ from the generating build's: golden values do "
    "not apply (the path-agreement tests here and the property tests of tests/core still run)";

bool GoldensApply() { return LibmFingerprint() == kGoldenLibmFingerprint; }

RunResult Fly(const GoldenCase& c) {
  Simulation sim(c.sim, c.controller);
  return sim.Run();
}

std::uint64_t OutputChecksum(const ControlOutput& o) {
  Fnv1a h;
  HashControlOutput(h, o);
  return h.value();
}

TEST(Equivalence, EveryGoldenCaseMatchesItsGoldenValue) {
  if (!GoldensApply()) GTEST_SKIP() << kOtherLibm;
  const std::vector<GoldenCase> cases = GoldenCases();
  ASSERT_EQ(cases.size(), kGoldenValues.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const GoldenValue& g = kGoldenValues[i];
    ASSERT_EQ(cases[i].name, g.name);
    const RunResult r = Fly(cases[i]);
    EXPECT_EQ(RunChecksum(r), g.checksum) << g.name << ": " << r.Describe();
    const std::vector<double> hf = HfShares(r);
    ASSERT_EQ(hf.size(), g.hf_shares.size()) << g.name;
    for (std::size_t j = 0; j < hf.size(); ++j)
      EXPECT_NEAR(hf[j], g.hf_shares[j], kHfShareTolerance) << g.name << " share " << j;
  }
}

TEST(Equivalence, EveryUnitCaseMatchesItsGoldenChecksum) {
  if (!GoldensApply()) GTEST_SKIP() << kOtherLibm;
  const std::vector<UnitChecksum> got = UnitChecksums();
  ASSERT_EQ(got.size(), kGoldenUnitChecksums.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].name, kGoldenUnitChecksums[i].name);
    EXPECT_EQ(got[i].checksum, kGoldenUnitChecksums[i].checksum) << got[i].name;
  }
}

TEST(Equivalence, TheComparisonSeesAOneUlpChange) {
  // Not vacuous: one ulp of plant mass changes the run's checksum, and one ulp of one input
  // changes the right-hand side's.
  GoldenCase c = GoldenCases().front();
  const std::uint64_t before = RunChecksum(Fly(c));
  c.sim.plant.mass = std::nextafter(c.sim.plant.mass, 1.0);
  EXPECT_NE(before, RunChecksum(Fly(c)));

  const EulerRateModel model(PaperTable1Parameters(), {});
  const ModelSample m = ModelSamples().front();
  Vec4 u = m.u;
  u[0] = std::nextafter(u[0], 2.0);
  EulerRateModel::State a, b;
  model.Derivative(m.x, model.PrepareInput(m.u), m.disturbance, a);
  model.Derivative(m.x, model.PrepareInput(u), m.disturbance, b);
  Fnv1a ha, hb;
  ha.Bytes(a.data(), sizeof(double) * EulerRateModel::kStateSize);
  hb.Bytes(b.data(), sizeof(double) * EulerRateModel::kStateSize);
  EXPECT_NE(ha.value(), hb.value());
}

TEST(Equivalence, ModelRightHandSideWithSharedTrigEqualsThePlainOverload) {
  for (const ModelCase& mc : ModelCases()) {
    const EulerRateModel model(PaperTable1Parameters(), mc.options);
    for (const ModelSample& m : ModelSamples()) {
      const EulerRateModel::Input input = model.PrepareInput(m.u);
      EulerRateModel::State shared, plain;
      model.Derivative(m.x, EulerRateModel::TrigOf(m.x), input, m.disturbance, shared);
      model.Derivative(m.x, input, m.disturbance, plain);
      ASSERT_EQ(
          0, std::memcmp(shared.data(), plain.data(), sizeof(double) * EulerRateModel::kStateSize))
          << mc.name;
    }
  }
}

TEST(Equivalence, ControllerSampledStepOutputsWhatEvaluateGivesWithTheHeldIntegral) {
  // Both timings share one evaluation: SampledStep's output is Evaluate's with the integral
  // states held by the controller, bit for bit, and Evaluate changes nothing (twice, same bits),
  // whatever reference yaw the controller saw before (its yaw trigonometry is cached).
  const VehicleParameters p = PaperTable1Parameters();
  for (const ControllerConfig& config : ControllerCases()) {
    CascadeController controller(config, p, 0.9);
    for (const ControllerSample& s : ControllerSamples()) {
      ControlOutput a, b, c;
      controller.Evaluate(s.t, s.m, s.ref, controller.integral(), a);
      controller.Evaluate(s.t, s.m, s.ref, controller.integral(), b);
      ASSERT_EQ(OutputChecksum(a), OutputChecksum(b)) << config.name << " Evaluate t " << s.t;
      controller.SampledStep(s.t, 0.005, s.m, s.ref, c);
      ASSERT_EQ(OutputChecksum(a), OutputChecksum(c)) << config.name << " SampledStep t " << s.t;
    }
  }
}

TEST(Equivalence, DisturbanceEvaluatorEqualsTheSpecsLoop) {
  for (const DisturbanceCase& dc : DisturbanceCases()) {
    const DisturbanceEvaluator evaluator(dc.spec);
    for (double t : DisturbanceTimes()) {
      const Vec6 a = evaluator.Evaluate(t), b = dc.spec.Evaluate(t);
      ASSERT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * 6)) << dc.name << " t " << t;
    }
  }
}

}  // namespace
}  // namespace quadsmc
