// The AVX batches of the math layer (built with -mavx: bench/CMakeLists.txt; run only where the
// CPU has AVX): ns per value, beside math_bench.cpp's scalar and SSE2 numbers.
#include <benchmark/benchmark.h>

#include <vector>

#include "quadsmc/math/batch.hpp"

namespace quadsmc::bench {
namespace {

template <class F>
void PerBatch4(benchmark::State& st, F&& f) {
  __builtin_cpu_init();
  if (!__builtin_cpu_supports("avx")) {
    st.SkipWithError("this CPU has no AVX");
    return;
  }
  std::vector<double> x(4096);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = -3.0 + 6.0 * static_cast<double>(i) / 4096.0;
  math::Batch<4> sink(0.0);
  for (auto _ : st) {
    for (std::size_t i = 0; i + 4 <= x.size(); i += 4) {
      math::Batch<4> b;
      for (int l = 0; l < 4; ++l) b.set(l, x[i + static_cast<std::size_t>(l)]);
      sink += f(b);
    }
    benchmark::DoNotOptimize(sink.v);
  }
  st.counters["ns_per_value"] = benchmark::Counter(
      static_cast<double>(x.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_AvxSinCos(benchmark::State& st) {
  PerBatch4(st, [](const math::Batch<4>& b) {
    math::Batch<4> s, c;
    math::SinCos(b, s, c);
    return s + c;
  });
}
void BM_AvxExp(benchmark::State& st) {
  PerBatch4(st, [](const math::Batch<4>& b) { return math::Exp(b); });
}
void BM_AvxAtan(benchmark::State& st) {
  PerBatch4(st, [](const math::Batch<4>& b) { return math::Atan(b); });
}
BENCHMARK(BM_AvxSinCos);
BENCHMARK(BM_AvxExp);
BENCHMARK(BM_AvxAtan);

}  // namespace
}  // namespace quadsmc::bench
