cmake_minimum_required(VERSION 3.25)
project(quadsmc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Quadrotor simulation and sliding-mode control (Kim et al. 2023, ASOSMC)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(QUADSMC_BUILD_TESTS "Build the quadsmc test suite" ON)
option(QUADSMC_BUILD_CLI "Build the quadsmc command-line tool" ON)
option(QUADSMC_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(QUADSMC_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(QUADSMC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(QUADSMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The AVX lane kernel (src/simulation/lanes_avx.cpp). OFF builds a binary that never executes an
# AVX instruction, for CPUs without AVX: the kernel's copies of shared inline functions are AVX
# code that the linker may pick for the whole program (docs/performance.md, "Flights in lanes").
option(QUADSMC_AVX_KERNEL "Build the AVX lane kernel" ON)
# The Python module (python/, docs/python.md; needs pybind11-dev). Off by default under the
# sanitizers: an ASan-built extension cannot be loaded into the system interpreter, which is not
# built with ASan (the ASan runtime must come first in the process).
if(QUADSMC_SANITIZE)
  set(quadsmc_python_default OFF)
else()
  set(quadsmc_python_default ON)
endif()
option(QUADSMC_BUILD_PYTHON "Build the quadsmc Python module" ${quadsmc_python_default})

include(cmake/QuadsmcWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# FFTW 3 (Debian libfftw3-dev): the tests' reference FFT for the spectral share, whose own FFT
# (src/metrics/power_spectrum_kernel.hpp) gives the same bits on every CPU; pkg-config file.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
# SLEEF (Debian libsleef-dev) is the elementary-function layer of the simulation and metrics
# (docs/performance.md, "The math layer"): its cinz functions give the same bits for every lane
# count and instruction set, so results depend neither on the CPU nor on the C library.
pkg_check_modules(SLEEF REQUIRED IMPORTED_TARGET sleef)

# No fused multiply-add anywhere: a contraction the compiler makes for one target and not another
# would change results between the scalar path, the SIMD lanes and other CPUs.
add_compile_options(-ffp-contract=off)

if(QUADSMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting malloc's alignment and frees dynamic storage through its own
  # offset header, while a library built without the sanitizer (libpagmo: pagmo's cmaes keeps
  # Eigen vectors that its own code allocates and our inlined destructor frees) uses plain
  # malloc and free: the two must agree. ASan's malloc on x86-64 returns 16-byte-aligned blocks,
  # Eigen's default alignment, so the plain path is right for both.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

add_subdirectory(src)

if(QUADSMC_BUILD_CLI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()

if(QUADSMC_BUILD_PYTHON AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

if(QUADSMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(QUADSMC_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(QUADSMC_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

include(cmake/QuadsmcPackage.cmake)
