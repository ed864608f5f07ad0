// The four-signal pass of spectrum.cpp in one AVX vector per butterfly (built with -mavx:
// src/CMakeLists.txt): the same operations lane by lane as the SSE2 pairs and the scalar path.
// It includes only power_spectrum_kernel.hpp, whose functions have internal linkage.
#include "power_spectrum_kernel.hpp"

namespace quadsmc::spectrum {

void PowerSumsOfFourAvx(const double* x, std::size_t count, const double* mean, std::size_t n,
                        std::size_t first_high, const double* const tables[4],
                        const std::uint32_t* bit_reverse, void* work, double* total, double* high) {
  typedef double Four __attribute__((vector_size(32)));
  const Twiddles tw{tables[0], tables[1], tables[2], tables[3], bit_reverse};
  PowerSums<Four>(x, count, 4, mean, n, first_high, tw, static_cast<Complex<Four>*>(work), total,
                  high);
}

}  // namespace quadsmc::spectrum
