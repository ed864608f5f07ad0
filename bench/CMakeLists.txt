# The Google Benchmark suite (preset `bench`: cmake --preset bench && cmake --build
# --preset bench; run build/bench/bench/quadsmc_bench). docs/performance.md has the numbers.
find_package(benchmark REQUIRED)

file(GLOB quadsmc_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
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
