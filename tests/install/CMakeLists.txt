# The installed package from a user's side (run.sh): install to a temporary prefix, build and
# run tests/install/consumer with find_package(crawler), run the installed program from another
# folder, and build + use the core alone (Eigen only). Not in sanitizer builds: the installed
# libraries would need the sanitizer runtime in the consumer's link too.
if(CRAWLER_SANITIZE OR CRAWLER_FUZZ)
  message(STATUS "crawler: install_test skipped in a sanitizer build")
  return()
endif()
add_test(NAME install_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${PROJECT_BINARY_DIR}/install-test ${CRAWLER_PYTHON_EXECUTABLE})
# Started first (it is the longest test) so it overlaps the others under ctest -j2.
set_tests_properties(install_test PROPERTIES TIMEOUT 900 COST 10000)
