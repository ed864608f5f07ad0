#pragma once
/// @file Strict Lyapunov certificate of the super-twisting reduced system for frozen gains
/// (docs/model.md §8 Eq. 13-20, §13 item 28; Moreno and Osorio, IEEE CDC 2008 and IEEE TAC 57(4),
/// 2012).
///
/// Reduced system (docs/model.md §8 Eq. 12 with the k3 restored):
///   x1' = -a |x1|^{1/2} sgn(x1) + x2,   x2' = -b sgn(x1),
/// with a = k1 + k2 mu1 and b = k3 mu2 frozen. With xi = (|x1|^{1/2} sgn x1, x2):
///   xi' = |xi1|^{-1} A xi,   A = [[-a/2, 1/2], [-b, 0]],
///   V = xi^T P xi,           A^T P + P A = -Q,   V' = -|xi1|^{-1} xi^T Q xi,
///   V' <= -sigma V^{1/2},    sigma = lambda_min^{1/2}(P) lambda_min(Q) / lambda_max(P),
///   T(x0) = 2 V^{1/2}(x0) / sigma.
/// The bound is a nominal, conservative estimate (docs/model.md §8 item 7). It holds for the
/// reduced system with constant gains; it is not a proof for ASOSMC, whose gains vary with s
/// (docs/model.md §8 items 1-3).

#include <Eigen/Core>
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <string_view>

namespace quadsmc::stability {

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;

/// Frozen gains of the reduced system (docs/model.md §8 Eq. 15): a multiplies |x1|^{1/2} sgn(x1) in
/// x1', b multiplies sgn(x1) in x2'. Units: a [s^{1/2}/T], b [s/T^2] in the units of the sliding
/// variable s (acceleration units inside the brackets of Eq. 8, docs/model.md §9).
struct FrozenGains {
  double a = 0.0;  ///< k1 + k2 mu1 (SOSMC: alpha)
  double b = 0.0;  ///< k3 mu2 (SOSMC: gamma)
};

/// A = [[-a/2, 1/2], [-b, 0]] (docs/model.md §8 Eq. 15).
Mat2 ReducedSystemMatrix(const FrozenGains& g);
/// P = [[2b + a^2/2, -a/2], [-a/2, 1]] (docs/model.md §8 Eq. 16, the Moreno-Osorio matrix).
Mat2 ClosedFormP(const FrozenGains& g);
/// Q = (a/2) [[2b + a^2, -a], [-a, 1]] (docs/model.md §8 Eq. 17-19), so that A^T P + P A = -Q.
Mat2 ClosedFormQ(const FrozenGains& g);

/// xi = (|x1|^{1/2} sgn x1, x2) (docs/model.md §8 Eq. 13).
Vec2 LyapunovCoordinates(const Vec2& x);
/// V(x) = xi^T P xi (docs/model.md §8 Eq. 13).
double LyapunovValue(const Mat2& p, const Vec2& x);

/// Numerical solution of the algebraic Lyapunov equation A^T P + P A = -Q.
struct LyapunovSolution {
  bool solved =
      false;  ///< false when the 4x4 Kronecker operator is singular (lambda_i + lambda_j = 0)
  Mat2 p = Mat2::Zero();
  /// ||A^T P + P A + Q||_F / (2 ||A||_F ||P||_F + ||Q||_F): the normwise backward error.
  double relative_residual = 0.0;
};

/// Solves A^T P + P A = -Q by the vectorised form (I (x) A^T + A^T (x) I) vec(P) = -vec(Q), a 4x4
/// full-pivoting LU with one step of iterative refinement; P is symmetrised. Fixed size, no heap.
LyapunovSolution SolveLyapunov(const Mat2& a, const Mat2& q);

/// Eigenvalues of a real 2x2 matrix, ordered by real part (then imaginary part).
std::array<std::complex<double>, 2> Eigenvalues(const Mat2& m);
/// Every eigenvalue has a strictly negative real part.
bool IsHurwitz(const Mat2& m);

/// Eigenvalues of a symmetric 2x2 matrix, ascending.
std::array<double, 2> SymmetricEigenvalues(const Mat2& m);
/// Positive definite: lambda_min > kDefinitenessTolerance * |lambda_max|, so that a matrix that
/// is singular up to rounding (b = 0 in Q) is not declared definite.
bool IsPositiveDefinite(const Mat2& m);
/// 64 eps: a symmetric 2x2 eigenvalue is accurate to a few eps ||M||; 64 eps leaves room for the
/// rounding of the closed-form entries and is still far below any meaningful lambda_min/lambda_max.
inline constexpr double kDefinitenessTolerance = 64.0 * 2.220446049250313e-16;

/// Why no finite-time certificate is given (or kNone when it holds).
enum class CertificateFailure {
  kNone,
  kNonFiniteGains,             ///< a or b is nan/inf (e.g. the literal mu2 at eps = 1/2)
  kIntegralGainNotPositive,    ///< b <= 0: A has an eigenvalue 0 (b = 0), Q singular, sigma = 0
  kSquareRootGainNotPositive,  ///< a <= 0: A not Hurwitz, Q not positive definite
  kNotHurwitz,                 ///< numerically, an eigenvalue of A has real part >= 0
  kPNotPositiveDefinite,
  kQNotPositiveDefinite,
  kSigmaNotPositive,  ///< sigma underflowed or is not finite
};

std::string_view CertificateFailureName(CertificateFailure f);
/// One plain sentence for the failure ("integral gain b = 0: A has an eigenvalue 0 ...").
std::string CertificateFailureText(CertificateFailure f);

/// Everything docs/model.md §8 derives for one pair of frozen gains and one initial state.
struct FrozenGainAnalysis {
  FrozenGains gains;
  Vec2 x0 = Vec2::Zero();      ///< (x1(0), x2(0)) = (s0, integral state)
  Mat2 a = Mat2::Zero();       ///< A
  Mat2 p = Mat2::Zero();       ///< closed-form P
  Mat2 q = Mat2::Zero();       ///< closed-form Q
  LyapunovSolution numerical;  ///< P from SolveLyapunov(A, Q)
  double p_mismatch = 0.0;     ///< ||P_numerical - P||_F / ||P||_F
  double q_mismatch = 0.0;     ///< ||-(A^T P + P A) - Q||_F / ||Q||_F with the closed-form P
  std::array<std::complex<double>, 2> eigenvalues_a{};
  bool hurwitz = false;
  bool p_positive_definite = false;
  bool q_positive_definite = false;
  double lambda_min_p = 0.0, lambda_max_p = 0.0;
  double lambda_min_q = 0.0, lambda_max_q = 0.0;
  double sigma = 0.0;  ///< sqrt(lambda_min P) lambda_min Q / lambda_max P; 0 without certificate
  double v0 = 0.0;     ///< V(x0)
  /// T(x0) = 2 V^{1/2}(x0) / sigma [s]; present only when the certificate holds. There is no
  /// "infinite time" value: a missing certificate is a status, never a number.
  std::optional<double> convergence_time;
  CertificateFailure failure = CertificateFailure::kNone;

  bool certified() const { return failure == CertificateFailure::kNone; }
  /// "finite-time certificate without disturbance (d = 0): T(x0) = 1355.8 s" or "no finite-time
  /// certificate: <reason>". The certificate is for the reduced channel with d = 0 only.
  std::string Describe() const;
};

/// docs/model.md §8 for frozen gains: A, closed-form P and Q, the numerical ALE solution compared
/// with them, eig(A), Hurwitz test, definiteness of P and Q, lambda_min/max, sigma, V(x0), T(x0).
/// Never throws: invalid gains yield a failure status.
FrozenGainAnalysis AnalyzeFrozenGains(const FrozenGains& g, const Vec2& x0);

}  // namespace quadsmc::stability
