# Journeys (issue 20): chains of commands a user runs, each fed the files the one before
# wrote. `ctest -L journeys`. They need the CMU data, Chromium and the Python module.
foreach(case knn_view_asf knn_view_bvh_python matrix_rows_embedding knn_geodesic_options reproduce_viewer)
  add_test(NAME journey_${case} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/journeys.py ${case}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(journey_${case} PROPERTIES LABELS journeys TIMEOUT 600 ENVIRONMENT
    "POSEGEO_CLI=$<TARGET_FILE:posegeo_cli>;POSEGEO_CHROMIUM=${POSEGEO_CHROMIUM};PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endforeach()
