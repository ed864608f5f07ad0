# Tests of the stability analysis (docs/model.md §8). The `quadsmc stability` output functions
# (app/stability_command.cpp) are compiled in directly, so they are tested without the CLI.
find_package(nlohmann_json 3.11 REQUIRED)
file(GLOB stability_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# analysis_test.cpp analyses the whole paper scenario once per process (a suite fixture): it is
# one CTest entry, so the analysis is not redone for each of its tests (minutes under ASan).
list(REMOVE_ITEM stability_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/analysis_test.cpp)

function(quadsmc_stability_test_program name)
  add_executable(${name} ${ARGN} ${PROJECT_SOURCE_DIR}/app/stability_command.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/app)
  target_link_libraries(${name} PRIVATE quadsmc nlohmann_json::nlohmann_json GTest::gtest
                                        GTest::gtest_main)
  quadsmc_set_warnings(${name})
endfunction()

quadsmc_stability_test_program(quadsmc_stability_tests ${stability_test_sources})
gtest_discover_tests(quadsmc_stability_tests DISCOVERY_TIMEOUT 60)

quadsmc_stability_test_program(quadsmc_stability_analysis_tests
                               ${CMAKE_CURRENT_SOURCE_DIR}/analysis_test.cpp)
add_test(NAME stability.analysis COMMAND quadsmc_stability_analysis_tests)
