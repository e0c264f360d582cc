# `vigo report` in headless Chromium (label "browser"; CI runs it).
add_test(NAME report_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_report_browser.py
                 $<TARGET_FILE:vigo> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
set_tests_properties(report_browser PROPERTIES LABELS "browser" TIMEOUT 600)
