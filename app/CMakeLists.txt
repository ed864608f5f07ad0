# The `quadsmc` command-line tool: run / check / list / equations / plot / stability.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

# Build facts for manifest.json. The compiler, flags and build type are fixed at configure time;
# the git commit (and whether tracked files differ from it) is read on every build by
# git_commit.cmake, which rewrites generated/git_commit.cpp only when they change.
find_package(Git QUIET)
set(quadsmc_git_source ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(quadsmc_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUTPUT=${quadsmc_git_source} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
                  BYPRODUCTS ${quadsmc_git_source}
                  COMMENT "Reading the git commit of the source tree"
                  VERBATIM)
string(TOUPPER "${CMAKE_BUILD_TYPE}" quadsmc_build_type_upper)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${quadsmc_build_type_upper}}" QUADSMC_CXX_FLAGS)
if(QUADSMC_SANITIZE)
  string(APPEND QUADSMC_CXX_FLAGS " -fsanitize=address,undefined")
endif()

# The plotting step: cmake/QuadsmcPlotPython.cmake finds a Python that imports
# matplotlib and sets QUADSMC_PLOT_PYTHON / QUADSMC_PLOT_SCRIPT; compiled in as defaults.
if(EXISTS ${PROJECT_SOURCE_DIR}/cmake/QuadsmcPlotPython.cmake)
  include(${PROJECT_SOURCE_DIR}/cmake/QuadsmcPlotPython.cmake)
endif()
if(NOT DEFINED QUADSMC_PLOT_PYTHON)
  set(QUADSMC_PLOT_PYTHON "")
endif()
if(NOT DEFINED QUADSMC_PLOT_SCRIPT OR NOT QUADSMC_PLOT_SCRIPT)
  set(QUADSMC_PLOT_SCRIPT "${PROJECT_SOURCE_DIR}/tools/plot/quadsmc_plot.py")
endif()

configure_file(build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.hpp @ONLY)

set(quadsmc_cli_sources main.cpp run_command.cpp output_writers.cpp metrics_json.cpp equations.cpp
    lanes_option.cpp
    plot_step.cpp list_command.cpp ${quadsmc_git_source})
set(QUADSMC_HAVE_STABILITY 0)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/stability_command.cpp AND TARGET quadsmc)
  file(GLOB quadsmc_stability_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/stability/*.cpp)
  if(quadsmc_stability_sources)
    list(APPEND quadsmc_cli_sources stability_command.cpp stability_cli.cpp)
    set(QUADSMC_HAVE_STABILITY 1)
  endif()
endif()

# Monte Carlo sweeps: `quadsmc sweep`, `merge` and `slurm` when src/sweep is built.
set(QUADSMC_HAVE_SWEEP 0)
if(TARGET quadsmc_sweep)
  list(APPEND quadsmc_cli_sources sweep_command.cpp merge_command.cpp slurm_command.cpp
       slurm_job.cpp)
  set(QUADSMC_HAVE_SWEEP 1)
endif()

# Gain tuning: `quadsmc tune` (and its Slurm job, on the sweep's job writer) when src/tune is
# built.
set(QUADSMC_HAVE_TUNE 0)
if(TARGET quadsmc_tune)
  list(APPEND quadsmc_cli_sources tune_command.cpp tune_slurm.cpp)
  set(QUADSMC_HAVE_TUNE 1)
endif()

add_executable(quadsmc_cli ${quadsmc_cli_sources})
set_target_properties(quadsmc_cli PROPERTIES OUTPUT_NAME quadsmc)
add_dependencies(quadsmc_cli quadsmc_git_commit)
target_include_directories(quadsmc_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(quadsmc_cli PRIVATE QUADSMC_HAVE_STABILITY=${QUADSMC_HAVE_STABILITY}
                                               QUADSMC_HAVE_SWEEP=${QUADSMC_HAVE_SWEEP}
                                               QUADSMC_HAVE_TUNE=${QUADSMC_HAVE_TUNE})
if(QUADSMC_HAVE_SWEEP)
  target_link_libraries(quadsmc_cli PRIVATE quadsmc_sweep)
endif()
if(QUADSMC_HAVE_TUNE)
  target_link_libraries(quadsmc_cli PRIVATE quadsmc_tune)
endif()
target_link_libraries(quadsmc_cli PRIVATE quadsmc::scenario CLI11::CLI11
                                          nlohmann_json::nlohmann_json)
quadsmc_set_warnings(quadsmc_cli)
install(TARGETS quadsmc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
