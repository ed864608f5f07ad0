# The core library: model, control, integration, trajectory, disturbance, environment (wind),
# sensors, simulation, metrics, stability. It never reads files (PX4 habit): scenario files are
# read by src/scenario.
set(QUADSMC_CORE_CONCERNS common math model control integration trajectory disturbance environment
    sensors simulation metrics stability)
set(QUADSMC_CORE_SOURCES)
foreach(concern IN LISTS QUADSMC_CORE_CONCERNS)
  file(GLOB concern_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${concern}/*.cpp)
  list(APPEND QUADSMC_CORE_SOURCES ${concern_sources})
endforeach()

if(NOT QUADSMC_AVX_KERNEL)
  list(REMOVE_ITEM QUADSMC_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/simulation/lanes_avx.cpp)
endif()
add_library(quadsmc ${QUADSMC_CORE_SOURCES})
if(NOT QUADSMC_AVX_KERNEL)
  target_compile_definitions(quadsmc PRIVATE QUADSMC_NO_AVX_KERNEL)
endif()
add_library(quadsmc::quadsmc ALIAS quadsmc)
target_include_directories(quadsmc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(quadsmc PUBLIC Eigen3::Eigen PkgConfig::SLEEF)
target_compile_features(quadsmc PUBLIC cxx_std_20)
set_target_properties(quadsmc PROPERTIES POSITION_INDEPENDENT_CODE ON)
quadsmc_set_warnings(quadsmc)
# The AVX lane kernel (src/simulation/lane_loop.hpp): AVX without FMA (-ffp-contract=off holds
# for every file), run only where the CPU has AVX (LaneKernelRuns). Eigen's alignment stays the
# baseline's 16 bytes, so every type the kernel shares with the rest of the library (configs,
# results) has one layout.
# The AVX halves of math/packed.cpp and metrics/spectrum.cpp include no inline function the rest
# of the library shares, so they are safe in every build and run only where the CPU has AVX.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/math/packed_avx.cpp
                            PROPERTIES COMPILE_OPTIONS "-mavx")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/metrics/spectrum_avx.cpp
                            PROPERTIES COMPILE_OPTIONS "-mavx;-Wno-psabi")
# -Wno-psabi in both kernels: GCC notes that a batch wider than the instruction set's registers
# is passed differently by value (unoptimised builds call the inline operators); every such
# function is internal to one kernel's inline namespace, so no call crosses the two conventions.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simulation/lanes_sse2.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wno-psabi")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/simulation/lanes_avx.cpp
                            PROPERTIES COMPILE_OPTIONS "-mavx;-Wno-psabi"
                            COMPILE_DEFINITIONS "EIGEN_MAX_STATIC_ALIGN_BYTES=16;EIGEN_MAX_ALIGN_BYTES=16")

# Scenario files (TOML) and result writers: a separate library so the core stays file-free.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scenario/CMakeLists.txt)
  add_subdirectory(scenario)
endif()

# Monte Carlo sweeps: built on the scenario library.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/CMakeLists.txt)
  add_subdirectory(sweep)
endif()

# Gain tuning: built on the sweep library.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tune/CMakeLists.txt)
  add_subdirectory(tune)
endif()
