# Locates the Python interpreter that draws quadsmc's figures (tools/plot).
#
# Sets two cache variables:
#   QUADSMC_PLOT_PYTHON  a python3 that can import matplotlib and numpy; empty when none is
#                        found. /usr/bin/python3 (Debian's, with python3-matplotlib) is tried
#                        first, then python3 on PATH (which may be a pyenv or venv python
#                        without matplotlib). A value given with -D is checked, not searched.
#   QUADSMC_PLOT_SCRIPT  absolute path of tools/plot/quadsmc_plot.py.
# and the internal cache variable QUADSMC_PLOT_PYTHON_WORKS (TRUE when QUADSMC_PLOT_PYTHON imports
# them; a cache variable so that every directory sees it, the module being included once).
include_guard(GLOBAL)

set(QUADSMC_PLOT_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/../tools/plot/quadsmc_plot.py")
cmake_path(NORMAL_PATH QUADSMC_PLOT_SCRIPT)
set(QUADSMC_PLOT_SCRIPT "${QUADSMC_PLOT_SCRIPT}" CACHE FILEPATH
    "Plotting script run by `quadsmc run` and `quadsmc plot`")

function(_quadsmc_python_can_plot result candidate)
  execute_process(COMMAND "${candidate}" -c "import matplotlib, numpy"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET TIMEOUT 60)
  if(NOT rc EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endfunction()

# An empty value (none found last time) searches again: matplotlib may have been installed.
if(QUADSMC_PLOT_PYTHON STREQUAL "")
  unset(QUADSMC_PLOT_PYTHON CACHE)
endif()
find_program(QUADSMC_PLOT_PYTHON NAMES python3
             HINTS /usr/bin
             VALIDATOR _quadsmc_python_can_plot
             DOC "Python interpreter that can import matplotlib (empty: none; figures skipped)")

set(_quadsmc_plot_works FALSE)
if(QUADSMC_PLOT_PYTHON)
  set(_quadsmc_plot_works TRUE)
  _quadsmc_python_can_plot(_quadsmc_plot_works "${QUADSMC_PLOT_PYTHON}")
  if(NOT _quadsmc_plot_works)
    message(WARNING "QUADSMC_PLOT_PYTHON = ${QUADSMC_PLOT_PYTHON} cannot import matplotlib and "
                    "numpy: figures will be skipped (install python3-matplotlib or set "
                    "QUADSMC_PLOT_PYTHON to another interpreter)")
  endif()
  message(STATUS "quadsmc figures: ${QUADSMC_PLOT_PYTHON} ${QUADSMC_PLOT_SCRIPT}")
else()
  set(QUADSMC_PLOT_PYTHON "" CACHE FILEPATH
      "Python interpreter that can import matplotlib (empty: none; figures skipped)" FORCE)
  message(STATUS "quadsmc figures: no python3 with matplotlib found; figures will be skipped "
                 "(install python3-matplotlib, or set QUADSMC_PLOT_PYTHON)")
endif()
set(QUADSMC_PLOT_PYTHON_WORKS ${_quadsmc_plot_works} CACHE INTERNAL
    "QUADSMC_PLOT_PYTHON can import matplotlib and numpy")
unset(_quadsmc_plot_works)
