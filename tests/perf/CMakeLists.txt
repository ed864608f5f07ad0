# The optimised core against golden values of the core before it (checksums of runs and of the
# model, controller and disturbance evaluator on fixed inputs), and the spectral share's FFT
# against FFTW, kissfft and a direct DFT.
file(GLOB perf_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(quadsmc_perf_tests ${perf_test_sources})
target_link_libraries(quadsmc_perf_tests PRIVATE quadsmc PkgConfig::FFTW3 GTest::gtest GTest::gtest_main)
quadsmc_set_warnings(quadsmc_perf_tests)
gtest_discover_tests(quadsmc_perf_tests DISCOVERY_TIMEOUT 60)

# Regenerates golden_values.inc (docs/performance.md, "Equivalence tests"); not a test.
add_executable(quadsmc_golden_generate golden_generate.cpp)
target_link_libraries(quadsmc_golden_generate PRIVATE quadsmc)
quadsmc_set_warnings(quadsmc_golden_generate)
