# Monte Carlo sweeps: [sweep] specs, counter-based draws, the thread pool, journal,
# shards and merge, statistics. Built on the scenario library (key-path overrides, validation).
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

add_library(quadsmc_sweep results.cpp slurm.cpp spec.cpp statistics.cpp sweep.cpp)
add_library(quadsmc::sweep ALIAS quadsmc_sweep)
target_include_directories(quadsmc_sweep PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:include>)
# src/ for scenario/strict_reader.hpp, the scenario library's strict table reader (not installed):
# the [sweep] table is read by the same reader as the rest of the file.
target_include_directories(quadsmc_sweep PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(quadsmc_sweep PUBLIC quadsmc_scenario Threads::Threads
                                    PRIVATE nlohmann_json::nlohmann_json)
target_compile_features(quadsmc_sweep PUBLIC cxx_std_20)
set_target_properties(quadsmc_sweep PROPERTIES POSITION_INDEPENDENT_CODE ON)
quadsmc_set_warnings(quadsmc_sweep)
