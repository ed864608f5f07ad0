# The interactive report.html in a real browser: headless Debian chromium driven by playwright-core
# (tools/report/node_modules, installed by `npm ci`), on the pages of the paper's run, a small
# sweep and a small tuning made by the built CLI. Reported skipped (exit 77) when chromium, node
# or the npm packages are missing.
# Label `plot`: the sanitizer preset's label filter leaves it out with the other plotting tests.
foreach(cli_target IN ITEMS quadsmc_cli)
  if(TARGET ${cli_target})
    add_test(NAME browser.report
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_report_test.sh
                     $<TARGET_FILE:${cli_target}> ${PROJECT_SOURCE_DIR}/scenarios/paper.toml
                     ${CMAKE_CURRENT_BINARY_DIR}/report
                     ${PROJECT_SOURCE_DIR}/tests/plot/data/sweep.toml
                     ${PROJECT_SOURCE_DIR}/scenarios/tune-fair.toml)
    set_tests_properties(browser.report PROPERTIES LABELS plot TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()
endforeach()
