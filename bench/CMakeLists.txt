# The Google Benchmark suite (preset `bench`: cmake --preset bench && cmake --build
# --preset bench; run build/bench/bench/quadsmc_bench). docs/performance.md has the numbers.
find_package(benchmark REQUIRED)

file(GLOB quadsmc_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM quadsmc_bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/python_bench.cpp)
add_executable(quadsmc_bench ${quadsmc_bench_sources})
target_link_libraries(quadsmc_bench PRIVATE quadsmc benchmark::benchmark benchmark::benchmark_main)
target_link_libraries(quadsmc_bench PRIVATE $<TARGET_NAME_IF_EXISTS:quadsmc_sweep>)  # sweep_bench.cpp
target_link_libraries(quadsmc_bench PRIVATE $<TARGET_NAME_IF_EXISTS:quadsmc_tune>)  # tune_bench.cpp
target_compile_definitions(quadsmc_bench PRIVATE
                           QUADSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The CLI process benchmark runs the tool built beside it (skipped when the CLI is not built).
if(TARGET quadsmc_cli)
  target_compile_definitions(quadsmc_bench PRIVATE QUADSMC_CLI_PATH="$<TARGET_FILE:quadsmc_cli>")
  add_dependencies(quadsmc_bench quadsmc_cli)
endif()
quadsmc_set_warnings(quadsmc_bench)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/math_bench.cpp PROPERTIES
                            COMPILE_OPTIONS "-Wno-psabi")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/math_bench_avx.cpp PROPERTIES
                            COMPILE_OPTIONS "-mavx;-Wno-psabi"
                            COMPILE_DEFINITIONS "EIGEN_MAX_STATIC_ALIGN_BYTES=16;EIGEN_MAX_ALIGN_BYTES=16")

# The Python module's benchmark (python_bench.cpp): a program of its own, since it embeds the
# interpreter and has its own main; run build/bench/bench/quadsmc_python_bench.
if(TARGET quadsmc_python)
  find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Embed)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  add_executable(quadsmc_python_bench python_bench.cpp)
  target_link_libraries(quadsmc_python_bench PRIVATE quadsmc_scenario quadsmc pybind11::embed
                                                     benchmark::benchmark)
  target_compile_definitions(quadsmc_python_bench PRIVATE
                             QUADSMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             QUADSMC_PYTHON_PACKAGE_DIR="${QUADSMC_PYTHON_PACKAGE_DIR}")
  add_dependencies(quadsmc_python_bench quadsmc_python)
  quadsmc_set_warnings(quadsmc_python_bench)
endif()
