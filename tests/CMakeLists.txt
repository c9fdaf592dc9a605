include(GoogleTest)

# Sanitizer builds: every test (and the `crawler` children the app tests start, which inherit
# the environment) reads the checked-in LeakSanitizer suppressions of third-party leaks.
# One variable only: gtest_discover_tests splits PROPERTIES values at ';'.
set(crawler_test_properties)
if(CRAWLER_SANITIZE OR CRAWLER_FUZZ)
  set(crawler_test_properties PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizer/lsan.supp:print_suppressions=0")
endif()

# crawler_test(NAME SOURCES a.cpp b.cpp LIBS crawler_x ...): one GoogleTest program, its tests
# registered with CTest one by one. Tests find shipped files through CRAWLER_SOURCE_DIR.
function(crawler_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${name} PRIVATE CRAWLER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CRAWLER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  crawler_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                       ${crawler_test_properties})
endfunction()

foreach(module ${CRAWLER_MODULES} robots app mpi install python layout)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(CRAWLER_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(fuzz)
endif()
