# The Python module's tests (pytest, tests/python/*.py): one ctest entry, label `python`, run by the
# interpreter the module is built for with the build tree's package first on PYTHONPATH. The CLI
# built beside it is what the module's results are compared with.
if(TARGET quadsmc_python)
  set(quadsmc_pytest_env
      "PYTHONPATH=${QUADSMC_PYTHON_PACKAGE_DIR}:${CMAKE_CURRENT_SOURCE_DIR}"
      "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET quadsmc_cli)
    list(APPEND quadsmc_pytest_env "QUADSMC_CLI=$<TARGET_FILE:quadsmc_cli>")
  endif()
  # No cache folder in the source tree (-p no:cacheprovider); temporary files under the build.
  add_test(NAME python_module
           COMMAND ${QUADSMC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-tmp ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_module PROPERTIES LABELS python ENVIRONMENT "${quadsmc_pytest_env}")
else()
  # The module is not built (QUADSMC_BUILD_PYTHON is OFF, as under the sanitizers): say so.
  add_test(NAME python_module
           COMMAND ${CMAKE_COMMAND} -E echo
                   "skipped: the Python module is not built (QUADSMC_BUILD_PYTHON=OFF)")
  set_tests_properties(python_module PROPERTIES LABELS python SKIP_REGULAR_EXPRESSION "skipped:")
endif()
