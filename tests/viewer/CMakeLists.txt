# posegeo view in headless Chromium (issue 14); skipped (77) without Chromium or a bundled page.
find_program(POSEGEO_CHROMIUM NAMES chromium chromium-browser google-chrome PATHS /usr/bin)
if(NOT POSEGEO_CHROMIUM)
  set(POSEGEO_CHROMIUM /usr/bin/chromium)
endif()
add_test(NAME view_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/view_test.py $<TARGET_FILE:posegeo_cli>
                 ${POSEGEO_CHROMIUM} ${CMAKE_CURRENT_BINARY_DIR}/work
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(view_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
