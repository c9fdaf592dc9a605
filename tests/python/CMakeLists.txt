# The Python module's tests (pytest, tests/python/test_*.py), run with the interpreter the module
# was built for (python/CMakeLists.txt: Debian's /usr/bin/python3 by default), from the source
# root, with PYTHONPATH=build/python as the README documents.
if(NOT TARGET crawler_python OR NOT TARGET crawler)
  return()
endif()
add_test(NAME python_test
         COMMAND ${CRAWLER_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_test PROPERTIES
                     ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CRAWLER_TEST_TMP=${PROJECT_BINARY_DIR}/python-test;CRAWLER_EXE=$<TARGET_FILE:crawler>"
                     TIMEOUT 600)
