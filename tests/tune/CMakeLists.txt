# Tuning tests: the optimisers on problems with a known optimum, the [tune] table's errors, the
# cost levels, determinism across threads, resume after an interruption, constraints against
# `quadsmc stability`'s verdicts, and end-to-end runs of the `quadsmc` binary.
if(NOT TARGET quadsmc_tune)
  return()
endif()
file(GLOB tune_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(quadsmc_tune_tests ${tune_test_sources})
target_link_libraries(quadsmc_tune_tests PRIVATE quadsmc_tune GTest::gtest GTest::gtest_main)
target_compile_definitions(quadsmc_tune_tests PRIVATE
                           QUADSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           QUADSMC_SWEEP_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/sweep/data"
                           QUADSMC_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
if(TARGET quadsmc_cli)
  add_dependencies(quadsmc_tune_tests quadsmc_cli)
  target_compile_definitions(quadsmc_tune_tests PRIVATE QUADSMC_CLI="$<TARGET_FILE:quadsmc_cli>")
endif()
quadsmc_set_warnings(quadsmc_tune_tests)
gtest_discover_tests(quadsmc_tune_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
