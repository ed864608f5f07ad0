#pragma once
// Replaces the global operator new/delete of a test program with counting versions. Include this
// header in exactly ONE translation unit of a test program: replacement allocation functions may
// not be inline.

#include <atomic>
#include <cstdlib>
#include <new>

namespace quadsmc::testing {
/// Every operator new of the program so far.
inline std::atomic<long> g_allocations{0};
}  // namespace quadsmc::testing

void* operator new(std::size_t n) {
  ++quadsmc::testing::g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// GCC pairs the free below with the `new` expressions it inlines around it and warns of a
// mismatch; it is the matching call, since every operator new here is malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
