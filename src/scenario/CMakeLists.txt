# Scenario files (TOML) <-> validated Scenario: the file-reading layer above the core library;
# atomic_file.cpp: the one whole-or-nothing writer of result files (CLI and sweep outputs).
find_package(tomlplusplus REQUIRED)

add_library(quadsmc_scenario atomic_file.cpp errors.cpp loader.cpp names.cpp paths.cpp
            strict_reader.cpp text.cpp writer.cpp)
add_library(quadsmc::scenario ALIAS quadsmc_scenario)
target_include_directories(quadsmc_scenario PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:include>)
# toml++ as the Debian shared library (TOML_HEADER_ONLY=0, exceptions on: toml::v3::ex); the
# public header uses toml::table, so consumers get the same settings through this target.
target_link_libraries(quadsmc_scenario PUBLIC quadsmc tomlplusplus::tomlplusplus)
target_compile_features(quadsmc_scenario PUBLIC cxx_std_20)
set_target_properties(quadsmc_scenario PROPERTIES POSITION_INDEPENDENT_CODE ON)
quadsmc_set_warnings(quadsmc_scenario)
