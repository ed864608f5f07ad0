# The plotting tool's tests (tools/plot): Python unittest modules run by CTest with
# the interpreter cmake/QuadsmcPlotPython.cmake found. Without one they are reported skipped.
include(${PROJECT_SOURCE_DIR}/cmake/QuadsmcPlotPython.cmake)

set(quadsmc_plot_test_modules test_claims test_figures test_interactive test_ladder test_pages test_plot_cli test_tune
    test_ranking test_real_run test_sweep)

if(NOT QUADSMC_PLOT_PYTHON_WORKS)
  foreach(module IN LISTS quadsmc_plot_test_modules)
    add_test(NAME plot.${module} COMMAND ${CMAKE_COMMAND} -E echo
             "skipped: no python3 with matplotlib (install python3-matplotlib)")
    set_tests_properties(plot.${module} PROPERTIES DISABLED TRUE LABELS plot)
  endforeach()
  return()
endif()

set(quadsmc_plot_env "PYTHONDONTWRITEBYTECODE=1" "QUADSMC_PLOT_SCRIPT=${QUADSMC_PLOT_SCRIPT}")
# The end-to-end test runs the real CLI when it is built (its target is added before tests/).
foreach(cli_target IN ITEMS quadsmc_cli quadsmc_app quadsmc-cli)
  if(TARGET ${cli_target})
    list(APPEND quadsmc_plot_env "QUADSMC_CLI=$<TARGET_FILE:${cli_target}>"
         "QUADSMC_SCENARIO=${PROJECT_SOURCE_DIR}/scenarios/paper.toml")
    break()
  endif()
endforeach()

foreach(module IN LISTS quadsmc_plot_test_modules)
  add_test(NAME plot.${module}
           COMMAND ${QUADSMC_PLOT_PYTHON} -B -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(plot.${module} PROPERTIES
                       ENVIRONMENT "${quadsmc_plot_env}" TIMEOUT 600 LABELS plot
                       SKIP_REGULAR_EXPRESSION "OK \\(skipped=[0-9]+\\)")
endforeach()
