# Scenario-library unit tests and end-to-end tests of the built `quadsmc` binary.
find_package(nlohmann_json 3.11 REQUIRED)

file(GLOB cli_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(quadsmc_cli_tests ${cli_test_sources})
target_link_libraries(quadsmc_cli_tests PRIVATE quadsmc::scenario nlohmann_json::nlohmann_json
                                                GTest::gtest GTest::gtest_main)
target_compile_definitions(quadsmc_cli_tests PRIVATE
                           QUADSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           QUADSMC_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
if(TARGET quadsmc_cli)
  add_dependencies(quadsmc_cli_tests quadsmc_cli)
  target_compile_definitions(quadsmc_cli_tests PRIVATE QUADSMC_CLI="$<TARGET_FILE:quadsmc_cli>")
endif()
quadsmc_set_warnings(quadsmc_cli_tests)
gtest_discover_tests(quadsmc_cli_tests DISCOVERY_TIMEOUT 60)
