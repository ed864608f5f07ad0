#include "quadsmc/stability/lyapunov.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace quadsmc::stability {

namespace {
using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;

// Column-major vec(): vec(A^T P) = (I (x) A^T) vec(P), vec(P A) = (A^T (x) I) vec(P).
Mat4 LyapunovOperator(const Mat2& a) {
  const Mat2 at = a.transpose();
  const Mat2 id = Mat2::Identity();
  Mat4 k;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      k.block<2, 2>(2 * i, 2 * j) = id(i, j) * at + at(i, j) * id;
    }
  }
  return k;
}

Vec4 Vectorise(const Mat2& m) { return Eigen::Map<const Vec4>(m.data()); }
Mat2 Unvectorise(const Vec4& v) { return Eigen::Map<const Mat2>(v.data()); }

double RelativeNorm(const Mat2& diff, const Mat2& ref) {
  const double n = ref.norm();
  return n > 0.0 ? diff.norm() / n : diff.norm();
}
}  // namespace

Mat2 ReducedSystemMatrix(const FrozenGains& g) {
  Mat2 a;
  a << -0.5 * g.a, 0.5, -g.b, 0.0;  // docs/model.md §8 Eq. 15
  return a;
}

Mat2 ClosedFormP(const FrozenGains& g) {
  Mat2 p;  // docs/model.md §8 Eq. 16 with P11 = 2b + a^2/2 (the Moreno-Osorio matrix)
  p << 2.0 * g.b + 0.5 * g.a * g.a, -0.5 * g.a, -0.5 * g.a, 1.0;
  return p;
}

Mat2 ClosedFormQ(const FrozenGains& g) {
  Mat2 q;  // docs/model.md §8 Eq. 17-19
  q << 2.0 * g.b + g.a * g.a, -g.a, -g.a, 1.0;
  return 0.5 * g.a * q;
}

Vec2 LyapunovCoordinates(const Vec2& x) {
  const double s = x(0);
  const double sg = static_cast<double>((s > 0.0) - (s < 0.0));
  return {std::sqrt(std::abs(s)) * sg, x(1)};
}

double LyapunovValue(const Mat2& p, const Vec2& x) {
  const Vec2 xi = LyapunovCoordinates(x);
  return xi.dot(p * xi);
}

LyapunovSolution SolveLyapunov(const Mat2& a, const Mat2& q) {
  LyapunovSolution out;
  if (!a.allFinite() || !q.allFinite()) return out;
  const Mat4 k = LyapunovOperator(a);
  const Eigen::FullPivLU<Mat4> lu(k);
  if (!lu.isInvertible()) return out;
  const Vec4 rhs = -Vectorise(q);
  Vec4 x = lu.solve(rhs);
  x += lu.solve(rhs - k * x);  // one step of iterative refinement
  Mat2 p = Unvectorise(x);
  p = 0.5 * (p + p.transpose()).eval();
  if (!p.allFinite()) return out;
  const Mat2 r = a.transpose() * p + p * a + q;
  const double scale = 2.0 * a.norm() * p.norm() + q.norm();
  out.solved = true;
  out.p = p;
  out.relative_residual = scale > 0.0 ? r.norm() / scale : r.norm();
  return out;
}

std::array<std::complex<double>, 2> Eigenvalues(const Mat2& m) {
  const Eigen::EigenSolver<Mat2> es(m, /*computeEigenvectors=*/false);
  std::array<std::complex<double>, 2> ev = {es.eigenvalues()(0), es.eigenvalues()(1)};
  std::sort(ev.begin(), ev.end(), [](const auto& l, const auto& r) {
    return l.real() != r.real() ? l.real() < r.real() : l.imag() < r.imag();
  });
  return ev;
}

bool IsHurwitz(const Mat2& m) {
  if (!m.allFinite()) return false;
  const auto ev = Eigenvalues(m);
  return ev[0].real() < 0.0 && ev[1].real() < 0.0;
}

std::array<double, 2> SymmetricEigenvalues(const Mat2& m) {
  Eigen::SelfAdjointEigenSolver<Mat2> es;
  es.computeDirect(m, Eigen::EigenvaluesOnly);
  return {es.eigenvalues()(0), es.eigenvalues()(1)};
}

bool IsPositiveDefinite(const Mat2& m) {
  if (!m.allFinite()) return false;
  const auto ev = SymmetricEigenvalues(m);
  return ev[0] > 0.0 && ev[0] > kDefinitenessTolerance * std::abs(ev[1]);
}

std::string_view CertificateFailureName(CertificateFailure f) {
  switch (f) {
    case CertificateFailure::kNone:
      return "none";
    case CertificateFailure::kNonFiniteGains:
      return "non_finite_gains";
    case CertificateFailure::kIntegralGainNotPositive:
      return "integral_gain_not_positive";
    case CertificateFailure::kSquareRootGainNotPositive:
      return "square_root_gain_not_positive";
    case CertificateFailure::kNotHurwitz:
      return "a_not_hurwitz";
    case CertificateFailure::kPNotPositiveDefinite:
      return "p_not_positive_definite";
    case CertificateFailure::kQNotPositiveDefinite:
      return "q_not_positive_definite";
    case CertificateFailure::kSigmaNotPositive:
      return "sigma_not_positive";
  }
  return "unknown";
}

std::string CertificateFailureText(CertificateFailure f) {
  switch (f) {
    case CertificateFailure::kNone:
      return "certificate holds";
    case CertificateFailure::kNonFiniteGains:
      return "the frozen gains are not finite";
    case CertificateFailure::kIntegralGainNotPositive:
      return "integral gain b <= 0: A is not Hurwitz (eigenvalue 0 at b = 0), Q is singular, "
             "sigma = 0 (docs/model.md §8 item 3)";
    case CertificateFailure::kSquareRootGainNotPositive:
      return "square-root gain a <= 0: A is not Hurwitz and Q is not positive definite";
    case CertificateFailure::kNotHurwitz:
      return "A is not Hurwitz";
    case CertificateFailure::kPNotPositiveDefinite:
      return "P is not positive definite";
    case CertificateFailure::kQNotPositiveDefinite:
      return "Q is not positive definite";
    case CertificateFailure::kSigmaNotPositive:
      return "sigma is not a positive finite number";
  }
  return "unknown";
}

std::string FrozenGainAnalysis::Describe() const {
  if (!certified()) return "no finite-time certificate: " + CertificateFailureText(failure);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", *convergence_time);
  return std::string("finite-time certificate without disturbance (d = 0): T(x0) = ") + buf + " s";
}

FrozenGainAnalysis AnalyzeFrozenGains(const FrozenGains& g, const Vec2& x0) {
  FrozenGainAnalysis r;
  r.gains = g;
  r.x0 = x0;
  if (!std::isfinite(g.a) || !std::isfinite(g.b) || !x0.allFinite()) {
    r.failure = CertificateFailure::kNonFiniteGains;
    return r;
  }
  r.a = ReducedSystemMatrix(g);
  r.p = ClosedFormP(g);
  r.q = ClosedFormQ(g);
  r.eigenvalues_a = Eigenvalues(r.a);
  r.hurwitz = IsHurwitz(r.a);
  r.numerical = SolveLyapunov(r.a, r.q);
  if (r.numerical.solved) r.p_mismatch = RelativeNorm(r.numerical.p - r.p, r.p);
  r.q_mismatch = RelativeNorm(-(r.a.transpose() * r.p + r.p * r.a) - r.q, r.q);
  const auto ep = SymmetricEigenvalues(r.p);
  const auto eq = SymmetricEigenvalues(r.q);
  r.lambda_min_p = ep[0];
  r.lambda_max_p = ep[1];
  r.lambda_min_q = eq[0];
  r.lambda_max_q = eq[1];
  r.p_positive_definite = IsPositiveDefinite(r.p);
  r.q_positive_definite = IsPositiveDefinite(r.q);
  r.v0 = LyapunovValue(r.p, x0);

  // Status in the order of the reasons' strength: the gains' signs decide analytically (A is
  // Hurwitz iff a > 0 and b > 0, docs/model.md §8), the numerical tests confirm.
  if (!(g.b > 0.0)) {
    r.failure = CertificateFailure::kIntegralGainNotPositive;
  } else if (!(g.a > 0.0)) {
    r.failure = CertificateFailure::kSquareRootGainNotPositive;
  } else if (!r.hurwitz) {
    r.failure = CertificateFailure::kNotHurwitz;
  } else if (!r.p_positive_definite) {
    r.failure = CertificateFailure::kPNotPositiveDefinite;
  } else if (!r.q_positive_definite) {
    r.failure = CertificateFailure::kQNotPositiveDefinite;
  }
  if (r.failure != CertificateFailure::kNone) return r;

  r.sigma = std::sqrt(r.lambda_min_p) * r.lambda_min_q / r.lambda_max_p;  // docs/model.md §8 Eq. 20
  if (!std::isfinite(r.sigma) || !(r.sigma > 0.0)) {
    r.sigma = 0.0;
    r.failure = CertificateFailure::kSigmaNotPositive;
    return r;
  }
  r.convergence_time = 2.0 * std::sqrt(r.v0) / r.sigma;  // T(x0) = 2 V^{1/2}(x0) / sigma
  return r;
}

}  // namespace quadsmc::stability
