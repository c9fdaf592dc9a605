# The source tree's own structure, checked without a build (issue 22: headers at their include path).
add_test(NAME layout_includes_name_files
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
