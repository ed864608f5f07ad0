# The Python module `quadsmc` (docs/python.md): the compiled extension _quadsmc and the package
# around it, laid out in the build tree as build/<preset>/python/quadsmc/ so that
# `PYTHONPATH=build/release/python python3 -c "import quadsmc"` works without installing.
#
# The interpreter is Debian's /usr/bin/python3 (the system Python 3.11 with python3-numpy and
# pybind11-dev), preferred over any other python3 first on PATH (pyenv): set Python3_EXECUTABLE
# to build for another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "The interpreter the quadsmc module is built for")
endif()
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

set(quadsmc_python_package ${CMAKE_CURRENT_BINARY_DIR}/quadsmc)
# For tests/python and bench/: the interpreter and the folder to put on PYTHONPATH.
set(QUADSMC_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")
set(QUADSMC_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "")

# The JSON documents the CLI writes (metrics.json, `stability --json`) are built by the CLI's own
# pure builders, compiled in here, so the module returns the same data as the files. NO_EXTRAS:
# no link-time optimisation (the flights run in the libraries, built without it; LTO only slows
# the link).
pybind11_add_module(quadsmc_python MODULE NO_EXTRAS
                    src/module.cpp src/scenario.cpp src/run.cpp src/closed_loop.cpp
                    src/analysis.cpp
                    ${PROJECT_SOURCE_DIR}/app/metrics_json.cpp
                    ${PROJECT_SOURCE_DIR}/app/stability_command.cpp)
set_target_properties(quadsmc_python PROPERTIES OUTPUT_NAME _quadsmc
                      LIBRARY_OUTPUT_DIRECTORY ${quadsmc_python_package})
target_include_directories(quadsmc_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                  ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(quadsmc_python PRIVATE quadsmc_tune quadsmc_sweep quadsmc_scenario quadsmc
                                             nlohmann_json::nlohmann_json)
quadsmc_set_warnings(quadsmc_python)

# The pure-Python part, copied next to the extension at build time (edits are picked up).
set(quadsmc_python_files __init__.py _quadsmc.pyi py.typed)
set(quadsmc_python_copies)
foreach(f IN LISTS quadsmc_python_files)
  add_custom_command(OUTPUT ${quadsmc_python_package}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/quadsmc/${f}
                             ${quadsmc_python_package}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/quadsmc/${f} VERBATIM)
  list(APPEND quadsmc_python_copies ${quadsmc_python_package}/${f})
endforeach()
add_custom_target(quadsmc_python_files ALL DEPENDS ${quadsmc_python_copies})
add_dependencies(quadsmc_python quadsmc_python_files)

# `cmake --install` puts the package into that interpreter's site-packages for locally installed
# packages (sysconfig's platlib: /usr/local/lib/python3.11/dist-packages on Debian, where pip
# installs; /usr/lib/python3/dist-packages is Debian's own), an absolute path whatever
# CMAKE_INSTALL_PREFIX is, so that python3 imports it from any folder.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
                        "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE quadsmc_python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE quadsmc_python_platlib_rc)
if(NOT quadsmc_python_platlib_rc EQUAL 0 OR NOT quadsmc_python_platlib)
  set(quadsmc_python_platlib ${Python3_SITEARCH})
endif()
set(QUADSMC_PYTHON_INSTALL_DIR "${quadsmc_python_platlib}" CACHE PATH
    "Where cmake --install puts the quadsmc Python package")
install(TARGETS quadsmc_python LIBRARY DESTINATION ${QUADSMC_PYTHON_INSTALL_DIR}/quadsmc)
foreach(f IN LISTS quadsmc_python_files)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/quadsmc/${f}
          DESTINATION ${QUADSMC_PYTHON_INSTALL_DIR}/quadsmc)
endforeach()
