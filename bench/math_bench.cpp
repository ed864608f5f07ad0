// The math layer's functions against glibc's (docs/performance.md, "The math layer"): ns per value
// for the scalar SLEEF functions the single-flight path calls and for the batches the lanes call
// (SSE2 here; the AVX batches in math_bench_avx.cpp).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "quadsmc/math/batch.hpp"

namespace quadsmc::bench {
namespace {

const std::vector<double>& Arguments() {
  static const std::vector<double> x = [] {
    std::vector<double> v(4096);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = -3.0 + 6.0 * static_cast<double>(i) / 4096.0;
    return v;
  }();
  return x;
}

template <class F>
void PerValue(benchmark::State& st, F&& f) {
  const std::vector<double>& x = Arguments();
  double sink = 0.0;
  for (auto _ : st) {
    for (std::size_t i = 0; i < x.size(); ++i) sink += f(x[i]);
    benchmark::DoNotOptimize(sink);
  }
  st.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(x.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <int N, class F>
void PerBatch(benchmark::State& st, F&& f) {
  const std::vector<double>& x = Arguments();
  math::Batch<N> sink(0.0);
  for (auto _ : st) {
    for (std::size_t i = 0; i + N <= x.size(); i += N) {
      math::Batch<N> b;
      for (int l = 0; l < N; ++l) b.set(l, x[i + static_cast<std::size_t>(l)]);
      sink += f(b);
    }
    benchmark::DoNotOptimize(sink.v);
  }
  st.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(x.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_GlibcSin(benchmark::State& st) {
  PerValue(st, [](double v) { return std::sin(v); });
}
void BM_SleefSin(benchmark::State& st) {
  PerValue(st, [](double v) { return math::Sin(v); });
}
void BM_GlibcSinCos(benchmark::State& st) {
  PerValue(st, [](double v) {
    double s, c;
    ::sincos(v, &s, &c);
    return s + c;
  });
}
void BM_SleefSinCos(benchmark::State& st) {
  PerValue(st, [](double v) {
    double s, c;
    math::SinCos(v, s, c);
    return s + c;
  });
}
void BM_GlibcExp(benchmark::State& st) {
  PerValue(st, [](double v) { return std::exp(v); });
}
void BM_SleefExp(benchmark::State& st) {
  PerValue(st, [](double v) { return math::Exp(v); });
}
void BM_GlibcAtan(benchmark::State& st) {
  PerValue(st, [](double v) { return std::atan(v); });
}
void BM_SleefAtan(benchmark::State& st) {
  PerValue(st, [](double v) { return math::Atan(v); });
}
void BM_Sse2SinCos(benchmark::State& st) {
  PerBatch<2>(st, [](const math::Batch<2>& b) {
    math::Batch<2> s, c;
    math::SinCos(b, s, c);
    return s + c;
  });
}
void BM_Sse2Exp(benchmark::State& st) {
  PerBatch<2>(st, [](const math::Batch<2>& b) { return math::Exp(b); });
}
void BM_Sse2Atan(benchmark::State& st) {
  PerBatch<2>(st, [](const math::Batch<2>& b) { return math::Atan(b); });
}
BENCHMARK(BM_GlibcSin);
BENCHMARK(BM_SleefSin);
BENCHMARK(BM_GlibcSinCos);
BENCHMARK(BM_SleefSinCos);
BENCHMARK(BM_Sse2SinCos);
BENCHMARK(BM_GlibcExp);
BENCHMARK(BM_SleefExp);
BENCHMARK(BM_Sse2Exp);
BENCHMARK(BM_GlibcAtan);
BENCHMARK(BM_SleefAtan);
BENCHMARK(BM_Sse2Atan);

}  // namespace
}  // namespace quadsmc::bench
