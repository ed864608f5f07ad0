// The premise of the math layer (docs/performance.md, "The math layer"): every SLEEF cinz
// function it uses gives the same bits at every width and on every instruction set, so a flight
// has the same bits alone, in any number of lanes and on any x86-64 CPU. Each function is
// evaluated on 2^17 arguments (its whole useful range, plus the edges) by the scalar "purec"
// build, by the layer's own scalar function, by the SSE2, SSE4.1, AVX and AVX-512 builds where
// this CPU runs them, and by math::Batch<2>, <4> and <8>, and compared bit for bit.
#include <gtest/gtest.h>
#include <sleef.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "math_layer_isa.hpp"
#include "quadsmc/math/batch.hpp"
#include "quadsmc/math/scalar.hpp"

namespace quadsmc::math_layer_test {
namespace {

constexpr std::size_t kArguments = std::size_t{1} << 17;

/// The same bits, or both NaN (a NaN's payload is not a result).
bool SameBits(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

const char* Name(Function f) {
  static const char* names[] = {"sin", "cos", "sincos.sin", "sincos.cos", "atan", "atan2",
                                "exp", "pow", "log",        "erfc",       "expm1"};
  return names[f];
}

/// Arguments spread over the function's range (log-uniform magnitudes where it spans decades),
/// then the edges: zeros of both signs, the smallest normal and subnormal, overflow and
/// underflow thresholds, infinities.
void Arguments(Function f, std::vector<double>& x, std::vector<double>& y) {
  std::mt19937_64 rng(0x5eedULL + static_cast<unsigned>(f));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  x.resize(kArguments);
  y.resize(kArguments);
  const auto magnitude = [&](double lo_exp, double hi_exp) {
    return std::pow(10.0, lo_exp + (hi_exp - lo_exp) * unit(rng));
  };
  const auto sign = [&] { return unit(rng) < 0.5 ? -1.0 : 1.0; };
  for (std::size_t i = 0; i < kArguments; ++i) {
    switch (f) {
      case kSin:
      case kCos:
      case kSinOfSinCos:
      case kCosOfSinCos:  // the angles of a flight and far beyond (argument reduction paths)
        x[i] = i % 4 == 0 ? sign() * magnitude(-8, 15) : -20.0 + 40.0 * unit(rng);
        break;
      case kAtan:
        x[i] = sign() * magnitude(-10, 10);
        break;
      case kAtan2:
        x[i] = sign() * magnitude(-6, 6);
        y[i] = sign() * magnitude(-6, 6);
        break;
      case kExp:
      case kExpm1:
        x[i] = i % 4 == 0 ? sign() * magnitude(-12, 2.9) : -50.0 + 100.0 * unit(rng);
        break;
      case kPow:  // the adaptive gains' |s|^0.5 and the draws' powers
        x[i] = magnitude(-8, 8);
        y[i] = -4.0 + 8.0 * unit(rng);
        break;
      case kLog:
        x[i] = magnitude(-300, 300);
        break;
      default:  // erfc
        x[i] = -10.0 + 40.0 * unit(rng);
        break;
    }
  }
  const double edges[] = {0.0,
                          -0.0,
                          std::numeric_limits<double>::min(),
                          std::numeric_limits<double>::denorm_min(),
                          1.0,
                          -1.0,
                          0.5,
                          709.78,
                          709.79,
                          -745.1,
                          -708.4,
                          1e300,
                          -1e300,
                          std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(),
                          3.141592653589793,
                          1.5707963267948966,
                          6.283185307179586};
  for (std::size_t e = 0; e < std::size(edges); ++e) {
    x[e] = edges[e];
    y[e] = edges[std::size(edges) - 1 - e];
  }
}

double Purec(Function f, double x, double y) {
  switch (f) {
    case kSin:
      return Sleef_cinz_sind1_u35purec(x);
    case kCos:
      return Sleef_cinz_cosd1_u35purec(x);
    case kSinOfSinCos:
      return Sleef_cinz_sincosd1_u35purec(x).x;
    case kCosOfSinCos:
      return Sleef_cinz_sincosd1_u35purec(x).y;
    case kAtan:
      return Sleef_cinz_atand1_u35purec(x);
    case kAtan2:
      return Sleef_cinz_atan2d1_u35purec(y, x);
    case kExp:
      return Sleef_cinz_expd1_u10purec(x);
    case kPow:
      return Sleef_cinz_powd1_u10purec(x, y);
    case kLog:
      return Sleef_cinz_logd1_u10purec(x);
    case kErfc:
      return Sleef_cinz_erfcd1_u15purec(x);
    default:
      return Sleef_cinz_expm1d1_u10purec(x);
  }
}

/// The layer's scalar function (what a flight alone calls).
double Layer(Function f, double x, double y) {
  double s = 0.0, c = 0.0;
  switch (f) {
    case kSin:
      return math::Sin(x);
    case kCos:
      return math::Cos(x);
    case kSinOfSinCos:
      math::SinCos(x, s, c);
      return s;
    case kCosOfSinCos:
      math::SinCos(x, s, c);
      return c;
    case kAtan:
      return math::Atan(x);
    case kAtan2:
      return math::Atan2(y, x);
    case kExp:
      return math::Exp(x);
    case kPow:
      return math::Pow(x, y);
    case kLog:
      return math::Log(x);
    case kErfc:
      return math::Erfc(x);
    default:
      return math::Expm1(x);
  }
}

/// The batch type's functions, where the layer has them (the lane kernels' calls).
template <int N>
bool EvaluateBatch(Function f, const double* x, const double* y, double* out, std::size_t n) {
  using B = math::Batch<N>;
  for (std::size_t i = 0; i < n; i += N) {
    B a, b, r, c;
    for (int l = 0; l < N; ++l) {
      math::SetLane(a, l, x[i + static_cast<std::size_t>(l)]);
      math::SetLane(b, l, y[i + static_cast<std::size_t>(l)]);
    }
    switch (f) {
      case kSin:
        r = math::Sin(a);
        break;
      case kCos:
        r = math::Cos(a);
        break;
      case kSinOfSinCos:
        math::SinCos(a, r, c);
        break;
      case kCosOfSinCos:
        math::SinCos(a, c, r);
        break;
      case kAtan:
        r = math::Atan(a);
        break;
      case kAtan2:
        r = math::Atan2(b, a);
        break;
      case kExp:
        r = math::Exp(a);
        break;
      case kPow:
        r = math::Pow(a, b);
        break;
      default:
        return false;  // log, erfc, expm1: scalar only in the layer
    }
    for (int l = 0; l < N; ++l) out[i + static_cast<std::size_t>(l)] = math::GetLane(r, l);
  }
  return true;
}

TEST(MathLayer, EveryFunctionHasTheSameBitsAtEveryWidthAndOnEveryInstructionSet) {
  __builtin_cpu_init();
  struct Width {
    const char* name;
    bool runs;
    void (*evaluate)(Function, const double*, const double*, double*, std::size_t);
  };
  const Width widths[] = {{"sse2", true, EvaluateSse2},
                          {"sse4.1", __builtin_cpu_supports("sse4.1") != 0, EvaluateSse4},
                          {"avx", __builtin_cpu_supports("avx") != 0, EvaluateAvx},
                          {"avx512f", __builtin_cpu_supports("avx512f") != 0, EvaluateAvx512}};
  std::string list = "purec, layer, batch2, batch4, batch8";
  for (const Width& w : widths)
    if (w.runs) list += std::string(", ") + w.name;
  RecordProperty("instruction_sets", list);
  std::vector<double> x, y, reference(kArguments), got(kArguments);
  for (int fi = 0; fi < kFunctionCount; ++fi) {
    const Function f = static_cast<Function>(fi);
    Arguments(f, x, y);
    for (std::size_t i = 0; i < kArguments; ++i) reference[i] = Purec(f, x[i], y[i]);
    const auto expect_same = [&](const char* variant) {
      std::size_t differing = 0, first = kArguments;
      for (std::size_t i = 0; i < kArguments; ++i)
        if (!SameBits(got[i], reference[i]) && differing++ == 0) first = i;
      EXPECT_EQ(differing, 0u) << Name(f) << " by " << variant << ": first at x = " << x[first]
                               << ", y = " << y[first] << ": " << got[first] << " vs purec "
                               << reference[first];
    };
    for (std::size_t i = 0; i < kArguments; ++i) got[i] = Layer(f, x[i], y[i]);
    expect_same("the layer's scalar function");
    if (EvaluateBatch<2>(f, x.data(), y.data(), got.data(), kArguments)) expect_same("Batch<2>");
    if (EvaluateBatch<4>(f, x.data(), y.data(), got.data(), kArguments)) expect_same("Batch<4>");
    if (EvaluateBatch<8>(f, x.data(), y.data(), got.data(), kArguments)) expect_same("Batch<8>");
    for (const Width& w : widths) {
      if (!w.runs) continue;
      w.evaluate(f, x.data(), y.data(), got.data(), kArguments);
      expect_same(w.name);
    }
  }
  std::printf("math layer compared on: %s\n", list.c_str());
}

}  // namespace
}  // namespace quadsmc::math_layer_test
