// docs/model.md §8: closed-form A, P, Q, the numerical Lyapunov solution, and the worked values of
// docs/model.md §8 item 7 (the z channel after the step, s0 = -3.75).

#include "quadsmc/stability/lyapunov.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "quadsmc/control/controller_config.hpp"
#include "quadsmc/stability/stability_analysis.hpp"

namespace quadsmc::stability {
namespace {

// Half a unit of the last digit docs/model.md §8 item 7 prints: "to their printed precision".
constexpr double Printed(double unit) { return 0.5 * unit; }

// Max-norm comparison of two 2x2 matrices (one helper for matrices).
::testing::AssertionResult MatNear(const Mat2& a, const Mat2& b, double tol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max |a - b| = " << err << " > " << tol << "\na =\n"
                                       << a << "\nb =\n"
                                       << b;
}

constexpr double kS0 = -3.75;  // docs/model.md §8 item 7: c e = 2.5 * (-1.5), e' = 0

TEST(SpecWorkedExample, SosmcZRow) {
  const FrozenGainAnalysis r = AnalyzeFrozenGains({1.0, 15.0}, Vec2(kS0, 0.0));
  Mat2 p, q;
  p << 30.5, -0.5, -0.5, 1.0;
  q << 15.5, -0.5, -0.5, 0.5;
  // The printed P and Q are exact (one decimal, no rounding): compare to rounding only.
  EXPECT_TRUE(MatNear(r.p, p, 1e-14));
  EXPECT_TRUE(MatNear(r.q, q, 1e-14));
  EXPECT_NEAR(r.v0, 114.4, Printed(0.1));
  EXPECT_NEAR(r.sigma, 0.01578, Printed(1e-5));
  ASSERT_TRUE(r.certified()) << r.Describe();
  EXPECT_NEAR(*r.convergence_time, 1356.0, Printed(1.0));
}

TEST(SpecWorkedExample, AsosmcZRowFromTable2Gains) {
  // K31 = 1, K33 = 12 (linear, beta), K32 = 15 (integral, gamma), eps = 0.65, mu frozen at s0.
  const ChannelGains g = FrozenChannelGains(AsosmcTable2(), kZ, FreezePoint::kGiven, kS0);
  ASSERT_TRUE(g.applicable);
  EXPECT_NEAR(g.mu1, 1.5192, Printed(1e-4));
  EXPECT_NEAR(g.mu2, 1.4835, Printed(1e-4));
  EXPECT_NEAR(g.gains.a, 19.231, Printed(1e-3));
  EXPECT_NEAR(g.gains.b, 22.252, Printed(1e-3));

  const FrozenGainAnalysis r = AnalyzeFrozenGains(g.gains, Vec2(kS0, 0.0));
  EXPECT_NEAR(r.p(0, 0), 229.414, Printed(1e-3));
  EXPECT_NEAR(r.p(0, 1), -9.6153, Printed(1e-4));
  EXPECT_NEAR(r.p(1, 0), -9.6153, Printed(1e-4));
  EXPECT_DOUBLE_EQ(r.p(1, 1), 1.0);
  EXPECT_NEAR(r.q(0, 0), 3983.86, Printed(1e-2));
  EXPECT_NEAR(r.q(0, 1), -184.909, Printed(1e-3));
  EXPECT_NEAR(r.q(1, 0), -184.909, Printed(1e-3));
  EXPECT_NEAR(r.q(1, 1), 9.6153, Printed(1e-4));
  EXPECT_NEAR(r.v0, 860.30, Printed(1e-2));
  EXPECT_NEAR(r.sigma, 3.46e-3, Printed(1e-5));
  ASSERT_TRUE(r.certified()) << r.Describe();
  EXPECT_NEAR(*r.convergence_time, 1.7e4, Printed(0.1e4));
}

TEST(SpecWorkedExample, PaperLiteralEq12DropsTheIntegralGain) {
  // docs/model.md §13 item 28 option: Eq. 12 as printed, x2' = -mu2 sgn(x1), so b = mu2 = 1.4835.
  const ChannelGains g = FrozenChannelGains(AsosmcTable2(), kZ, FreezePoint::kGiven, kS0,
                                            ReducedSystemForm::kPaperLiteral);
  EXPECT_NEAR(g.gains.b, 1.4835, Printed(1e-4));
  EXPECT_NEAR(g.gains.a, 19.231, Printed(1e-3));  // a is unchanged
  // SOSMC has no mu: its Eq. 10 gains are unaffected.
  const ChannelGains s = FrozenChannelGains(SosmcTable2(), kZ, FreezePoint::kGiven, kS0,
                                            ReducedSystemForm::kPaperLiteral);
  EXPECT_EQ(s.gains.b, 15.0);
}

TEST(SpecWorkedExample, AsosmcFrozenAtZeroHasNoCertificate) {
  // docs/model.md §8 item 7 last row and item 3: mu2(0) = 0, so b = 0, sigma = 0, T = "infinity" is
  // not a time: the analysis must report the missing certificate, not a number.
  const ChannelGains g = FrozenChannelGains(AsosmcTable2(), kZ, FreezePoint::kZero);
  EXPECT_EQ(g.mu2, 0.0);
  EXPECT_EQ(g.gains.b, 0.0);
  const FrozenGainAnalysis r = AnalyzeFrozenGains(g.gains, Vec2(kS0, 0.0));
  EXPECT_FALSE(r.certified());
  EXPECT_EQ(r.failure, CertificateFailure::kIntegralGainNotPositive);
  EXPECT_FALSE(r.convergence_time.has_value());
  EXPECT_EQ(r.sigma, 0.0);
  EXPECT_FALSE(r.hurwitz);
  EXPECT_FALSE(r.q_positive_definite);
  // An eigenvalue of A is 0 (characteristic polynomial l^2 + (a/2) l + b/2 with b = 0).
  EXPECT_LE(std::abs(r.eigenvalues_a[1]), 1e-15 * g.gains.a);
  EXPECT_NEAR(r.eigenvalues_a[0].real(), -0.5 * g.gains.a, 1e-15 * g.gains.a);
  EXPECT_NE(r.Describe().find("no finite-time certificate"), std::string::npos) << r.Describe();
  EXPECT_EQ(r.Describe().find("inf"), std::string::npos) << r.Describe();
}

TEST(FrozenGains, ClosedFormPAndQSatisfyTheLyapunovEquation) {
  // A^T P + P A = -Q holds identically in a and b (docs/model.md §8, verified symbolically there).
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> log_gain(-3.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const FrozenGains g{std::pow(10.0, log_gain(rng)), std::pow(10.0, log_gain(rng))};
    const Mat2 a = ReducedSystemMatrix(g), p = ClosedFormP(g), q = ClosedFormQ(g);
    const Mat2 residual = a.transpose() * p + p * a + q;
    // Entries up to ~a^3 and b a: a few eps relative to the largest term.
    const double scale = 2.0 * a.norm() * p.norm() + q.norm();
    EXPECT_LE(residual.norm(), 8.0 * 2.2e-16 * scale) << "a = " << g.a << ", b = " << g.b;
    EXPECT_NEAR(q.determinant(), 0.5 * g.a * g.a * g.b, 1e-12 * q.norm() * q.norm())
        << "det Q = a^2 b / 2 (docs/model.md §8)";
    EXPECT_NEAR(p.determinant(), 0.25 * (g.a * g.a + 8.0 * g.b), 1e-12 * p.norm() * p.norm())
        << "det P = (a^2 + 8 b) / 4 (docs/model.md §8)";
  }
}

TEST(FrozenGains, HurwitzExactlyWhenBothGainsArePositive) {
  // lambda^2 + (a/2) lambda + b/2: Routh-Hurwitz for a quadratic is a > 0 and b > 0.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> gain(-5.0, 5.0);
  for (int i = 0; i < 1000; ++i) {
    const FrozenGains g{gain(rng), gain(rng)};
    EXPECT_EQ(IsHurwitz(ReducedSystemMatrix(g)), g.a > 0.0 && g.b > 0.0)
        << "a = " << g.a << ", b = " << g.b;
  }
}

TEST(FrozenGains, CertificateHoldsForAllPositiveGains) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> log_gain(-2.0, 2.0), s(-5.0, 5.0);
  for (int i = 0; i < 500; ++i) {
    const FrozenGains g{std::pow(10.0, log_gain(rng)), std::pow(10.0, log_gain(rng))};
    const Vec2 x0(s(rng), s(rng));
    const FrozenGainAnalysis r = AnalyzeFrozenGains(g, x0);
    ASSERT_TRUE(r.certified()) << "a = " << g.a << ", b = " << g.b << ": " << r.Describe();
    // The bound's ingredients, recomputed from their definitions.
    const double tr = r.p.trace(), det = r.p.determinant();
    const double lmin_p = 0.5 * (tr - std::sqrt(tr * tr - 4.0 * det));
    EXPECT_NEAR(r.lambda_min_p, lmin_p, 1e-9 * r.lambda_max_p);
    const Vec2 xi(std::sqrt(std::abs(x0(0))) * (x0(0) > 0 ? 1.0 : -1.0), x0(1));
    EXPECT_NEAR(r.v0, xi.dot(r.p * xi), 1e-12 * (1.0 + r.v0));
    EXPECT_NEAR(*r.convergence_time, 2.0 * std::sqrt(r.v0) / r.sigma, 1e-12 * *r.convergence_time);
    EXPECT_LT(r.p_mismatch, 1e-9) << "numerical P vs closed form, a = " << g.a << ", b = " << g.b;
  }
}

TEST(FrozenGains, NegativeOrNonFiniteGainsAreReportedNotComputed) {
  EXPECT_EQ(AnalyzeFrozenGains({-1.0, 2.0}, Vec2(1.0, 0.0)).failure,
            CertificateFailure::kSquareRootGainNotPositive);
  EXPECT_EQ(AnalyzeFrozenGains({1.0, -2.0}, Vec2(1.0, 0.0)).failure,
            CertificateFailure::kIntegralGainNotPositive);
  const auto nan = AnalyzeFrozenGains({std::nan(""), 1.0}, Vec2(1.0, 0.0));
  EXPECT_EQ(nan.failure, CertificateFailure::kNonFiniteGains);
  EXPECT_FALSE(nan.convergence_time.has_value());
  // The literal mu2 of docs/model.md §7 is singular at eps = 1/2 (the Table 2 attitude value).
  ControllerConfig c = AsosmcTable2();
  c.mu2_form = Mu2Form::kPaperLiteral;
  const ChannelGains g = FrozenChannelGains(c, kRoll, FreezePoint::kZero);
  EXPECT_FALSE(std::isfinite(g.gains.b));
  EXPECT_EQ(AnalyzeFrozenGains(g.gains, Vec2(1.0, 0.0)).failure,
            CertificateFailure::kNonFiniteGains);
}

// A random Hurwitz matrix: a random matrix shifted left of its rightmost eigenvalue.
Mat2 RandomHurwitz(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> entry(-10.0, 10.0), margin(0.01, 5.0);
  Mat2 m;
  m << entry(rng), entry(rng), entry(rng), entry(rng);
  const auto ev = Eigenvalues(m);
  return m - (ev[1].real() + margin(rng)) * Mat2::Identity();
}

TEST(LyapunovSolver, ResidualBelow1e12RelativeForRandomHurwitzA) {
  std::mt19937_64 rng(20231108);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Mat2 a = RandomHurwitz(rng);
    ASSERT_TRUE(IsHurwitz(a));
    Mat2 l;
    l << entry(rng), 0.0, entry(rng), entry(rng);
    const Mat2 q = l * l.transpose() + 1e-3 * Mat2::Identity();  // symmetric positive definite
    const LyapunovSolution s = SolveLyapunov(a, q);
    ASSERT_TRUE(s.solved);
    // Residual recomputed here, relative to the size of the equation's terms.
    const Mat2 r = a.transpose() * s.p + s.p * a + q;
    const double rel = r.norm() / (2.0 * a.norm() * s.p.norm() + q.norm());
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-12) << "A =\n" << a;
    EXPECT_NEAR(s.relative_residual, rel, 1e-15);
    // Lyapunov's theorem: A Hurwitz and Q > 0 give a unique P > 0.
    EXPECT_TRUE(IsPositiveDefinite(s.p)) << "A =\n" << a << "\nP =\n" << s.p;
    EXPECT_EQ(s.p(0, 1), s.p(1, 0));
  }
  RecordProperty("worst_relative_residual", std::to_string(worst));
}

TEST(LyapunovSolver, SingularOperatorIsReportedUnsolved) {
  // Eigenvalues +-i: lambda_1 + lambda_2 = 0 makes I (x) A^T + A^T (x) I singular.
  Mat2 a;
  a << 0.0, 1.0, -1.0, 0.0;
  EXPECT_FALSE(SolveLyapunov(a, Mat2::Identity()).solved);
  EXPECT_FALSE(IsHurwitz(a));
}

TEST(LyapunovSolver, AgreesWithTheClosedFormOfTheWorkedExamples) {
  for (const FrozenGains& g : {FrozenGains{1.0, 15.0}, FrozenGains{19.23067609, 22.2524146}}) {
    const FrozenGainAnalysis r = AnalyzeFrozenGains(g, Vec2(kS0, 0.0));
    ASSERT_TRUE(r.numerical.solved);
    EXPECT_TRUE(MatNear(r.numerical.p, r.p, 1e-12 * r.p.norm()));
    EXPECT_LT(r.q_mismatch, 1e-14);
  }
}

TEST(Definiteness, SingularUpToRoundingIsNotDefinite) {
  Mat2 m;
  m << 1.0, 1.0, 1.0, 1.0;  // eigenvalues 0 and 2
  EXPECT_FALSE(IsPositiveDefinite(m));
  m(1, 1) = 1.0 + 1e-6;  // eigenvalue 5e-7, far above rounding
  EXPECT_TRUE(IsPositiveDefinite(m));
  EXPECT_FALSE(IsPositiveDefinite(-Mat2::Identity()));
}

}  // namespace
}  // namespace quadsmc::stability
