# crawler_bench(NAME SOURCES ... LIBS ...): one Google Benchmark program (not a CTest test:
# figures come from running it, see README "Benchmarks").
function(crawler_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE CRAWLER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  crawler_warnings(${name})
endfunction()

file(GLOB bench_modules LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${bench_modules})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
