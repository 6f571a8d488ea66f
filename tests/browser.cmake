# report.html (docs/reports.md) opened in Debian's chromium, headless, driven through the DevTools
# protocol by puppeteer-core (tests/browser/package.json; `npm ci` by scripts/setup or the script).
#
# report.browser: the reports of a shortened E1 run (12 s of 103: the approach and the start of the
# sine, for cost), an E2 tension run (whole, 16 s) and a two-method comparison (reach, whole: 12 s),
# a sweep folder made of two of them, and the index of all; screenshots in
# build/report-browser/screenshots/.
add_test(NAME report.browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_test.sh $<TARGET_FILE:duet> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR}/report-browser)
# slow: three simulations (about a minute in Release); the sanitizer stage skips it
set_tests_properties(report.browser PROPERTIES LABELS "report;slow" TIMEOUT 900)

# report.e1_full_size: the report of the full 103 s E1 run (scenario.e1_tracking_constrained's
# folder) is under 5 MB without its video (deterministic: the decimation keeps 2 rows per pixel
# column whatever the log's length)
set_tests_properties(scenario.e1_tracking_constrained PROPERTIES FIXTURES_SETUP e1_full_run)
add_test(NAME report.e1_full_size
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_size.sh $<TARGET_FILE:duet>
                 ${CMAKE_BINARY_DIR}/scenario-runs/e1_tracking_constrained 5000000)
set_tests_properties(report.e1_full_size PROPERTIES LABELS "report;slow" FIXTURES_REQUIRED e1_full_run TIMEOUT 300)

# a folder that is not there: bad input, exit 2
add_test(NAME report.bad_folder
         COMMAND sh -c "\"$0\" report \"$1\"; test $? -eq 2" $<TARGET_FILE:duet> ${CMAKE_BINARY_DIR}/no-such-run)
set_tests_properties(report.bad_folder PROPERTIES LABELS "report")
