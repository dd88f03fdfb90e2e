# The browser viewer (issue 14): the page bundled from viewer/ by npm at build time, and the
# posegeo_view layer that writes scene data into it. Included from the top-level CMakeLists.
find_program(POSEGEO_NPM npm)
set(POSEGEO_VIEWER_PAGE ${PROJECT_BINARY_DIR}/viewer/page.html)
file(GLOB POSEGEO_VIEWER_INPUTS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/viewer/src/* ${PROJECT_SOURCE_DIR}/viewer/scripts/*)
add_custom_command(
  OUTPUT ${POSEGEO_VIEWER_PAGE}
  COMMAND ${CMAKE_COMMAND} -DNPM=${POSEGEO_NPM} -DSRC=${PROJECT_SOURCE_DIR}/viewer
          -DWORK=${PROJECT_BINARY_DIR}/viewer -DOUT=${POSEGEO_VIEWER_PAGE}
          -P ${PROJECT_SOURCE_DIR}/viewer/build_page.cmake
  DEPENDS ${POSEGEO_VIEWER_INPUTS} ${PROJECT_SOURCE_DIR}/viewer/package.json
          ${PROJECT_SOURCE_DIR}/viewer/package-lock.json ${PROJECT_SOURCE_DIR}/viewer/build_page.cmake
  COMMENT "Bundling the viewer page (three.js, esbuild)"
  VERBATIM)
add_custom_target(posegeo_viewer_page DEPENDS ${POSEGEO_VIEWER_PAGE})
if(NOT POSEGEO_NPM)
  message(WARNING "npm not found: posegeo view will say how to enable it (install nodejs and npm, re-run cmake)")
endif()

file(GLOB POSEGEO_VIEW_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/view/*.cpp)
posegeo_layer(posegeo_view SOURCES ${POSEGEO_VIEW_SOURCES}
              DEPS posegeo_measures posegeo_learn posegeo_dataset $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
add_dependencies(posegeo_view posegeo_viewer_page)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/view/page_blob.cpp PROPERTIES
  OBJECT_DEPENDS ${POSEGEO_VIEWER_PAGE}
  COMPILE_DEFINITIONS "POSEGEO_VIEWER_PAGE_FILE=\"${POSEGEO_VIEWER_PAGE}\"")
