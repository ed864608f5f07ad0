# Gain tuning (`quadsmc tune`): the [tune] spec, the optimisers (pagmo: CMA-ES, PSO; NLopt: COBYLA,
# BOBYQA, Nelder-Mead), candidate costs, the history and its resume. Built on the sweep library
# (key-path overrides, the [sweep] draws of a robust objective, the metric layout).
find_package(Threads REQUIRED)
find_package(pagmo REQUIRED)
# Debian ships NLopt's CMake files twice (nlopt/ and nlopt_cxx/); nlopt.hpp is header-only over
# the C library, so either target serves.
find_package(NLopt REQUIRED)

add_library(quadsmc_tune optimizer.cpp slurm.cpp spec.cpp tuner.cpp)
add_library(quadsmc::tune ALIAS quadsmc_tune)
target_include_directories(quadsmc_tune PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:include>)
# src/ for scenario/strict_reader.hpp: the [tune] table is read by the scenario's strict reader.
target_include_directories(quadsmc_tune PRIVATE ${PROJECT_SOURCE_DIR}/src)
if(TARGET NLopt::nlopt)
  set(quadsmc_nlopt NLopt::nlopt)
else()
  set(quadsmc_nlopt NLopt::nlopt_cxx)
endif()
target_link_libraries(quadsmc_tune PUBLIC quadsmc_sweep Threads::Threads
                                   PRIVATE Pagmo::pagmo ${quadsmc_nlopt})
target_compile_features(quadsmc_tune PUBLIC cxx_std_20)
set_target_properties(quadsmc_tune PROPERTIES POSITION_INDEPENDENT_CODE ON)
quadsmc_set_warnings(quadsmc_tune)
