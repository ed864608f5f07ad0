# Sweep tests: draws, specs, rows, statistics, determinism across threads, shards and
# resumes, and end-to-end runs of the `quadsmc` binary (a real SIGKILL part-way, exit codes).
if(NOT TARGET quadsmc_sweep)
  return()
endif()
file(GLOB sweep_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(quadsmc_sweep_tests ${sweep_test_sources})
target_link_libraries(quadsmc_sweep_tests PRIVATE quadsmc_sweep GTest::gtest GTest::gtest_main)
target_compile_definitions(quadsmc_sweep_tests PRIVATE
                           QUADSMC_SWEEP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TARGET quadsmc_cli)
  add_dependencies(quadsmc_sweep_tests quadsmc_cli)
  target_compile_definitions(quadsmc_sweep_tests PRIVATE QUADSMC_CLI="$<TARGET_FILE:quadsmc_cli>")
endif()
quadsmc_set_warnings(quadsmc_sweep_tests)
gtest_discover_tests(quadsmc_sweep_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
