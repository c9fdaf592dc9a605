cmake_minimum_required(VERSION 3.20)
project(crawler VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CRAWLER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CRAWLER_WERROR "Treat warnings in our own code as errors" ON)
option(CRAWLER_BUILD_BENCH "Build the Google Benchmark programs" ON)

option(CRAWLER_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; see tests/fuzz/run.sh)" OFF)

if(CRAWLER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's ASan instrumentation makes -Wmaybe-uninitialized report false positives inside
    # libstdc++ (std::function in <regex>, tests/app/cli_exit_test.cpp), fatal with -Werror;
    # the plain build keeps the warning.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
if(CRAWLER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "CRAWLER_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++): no fuzz targets")
  else()
    # coverage for libFuzzer everywhere, ASan + UBSan; tests/fuzz adds libFuzzer's main
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
  endif()
endif()

find_package(PkgConfig REQUIRED)
# Bullet: the double-precision build, flags and libraries from ONE .pc file (DESIGN.md pitfall).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(assimp REQUIRED)  # STL / OBJ meshes in URDFs
find_package(GTest REQUIRED)

# Warnings for our own targets only (third-party headers come in as SYSTEM).
function(crawler_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  if(CRAWLER_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Our headers are included as "crawler/<module>/<file>.hpp", the names they are installed
# under, so they cannot collide with a user's own "env/env.hpp". In the source tree they live
# in lib/<module>/; the build tree maps the prefix onto lib/ with one symbolic link.
set(CRAWLER_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${CRAWLER_INCLUDE_DIR})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/lib ${CRAWLER_INCLUDE_DIR}/crawler SYMBOLIC)

enable_testing()

# Modules in dependency order: robot <- sim <- env <- {policy, is, ga} <- learn <- experiment;
# render <- robot. A module folder without a CMakeLists.txt is not built yet.
set(CRAWLER_MODULES core robot sim env policy is ga learn render experiment)
foreach(module ${CRAWLER_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/${module}/CMakeLists.txt)
    add_subdirectory(lib/${module})
  endif()
endforeach()

add_subdirectory(app)
add_subdirectory(tests)
if(CRAWLER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
