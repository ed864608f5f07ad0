file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The math layer's functions at each SLEEF width, each file built for its instruction set and
# called only where the CPU runs it (math_layer_test.cpp).
set(math_layer_isa_sources ${CMAKE_CURRENT_SOURCE_DIR}/math_layer_sse2.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/math_layer_sse4.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/math_layer_avx.cpp ${CMAKE_CURRENT_SOURCE_DIR}/math_layer_avx512.cpp)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/math_layer_sse4.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/math_layer_avx.cpp PROPERTIES COMPILE_OPTIONS "-mavx")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/math_layer_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f")
add_executable(quadsmc_core_tests ${core_test_sources} ${math_layer_isa_sources})
target_link_libraries(quadsmc_core_tests PRIVATE quadsmc GTest::gtest GTest::gtest_main)
quadsmc_set_warnings(quadsmc_core_tests)
gtest_discover_tests(quadsmc_core_tests DISCOVERY_TIMEOUT 60)
