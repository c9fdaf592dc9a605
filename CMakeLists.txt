cmake_minimum_required(VERSION 3.20)
project(crawler VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CRAWLER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# -Werror is for CI and developers (the README's commands and .ci/run turn it on), not for
# users building the package with another compiler.
option(CRAWLER_WERROR "Treat warnings in our own code as errors" OFF)
# What to build. The core (crawler_core, env_core, policy, is, ga, peers, learn) needs Eigen,
# pagmo for peers and TBB for learn.
option(CRAWLER_BUILD_SIM "Build robot, sim, env (CrawlerEnv), io and experiment (Bullet, urdfdom, assimp, TBB, nlohmann-json)" ON)
option(CRAWLER_BUILD_RENDER "Build the OSMesa renderer (needs CRAWLER_BUILD_SIM: it draws a RobotModel)" ON)
option(CRAWLER_BUILD_APP "Build the crawler program (needs CRAWLER_BUILD_SIM and CRAWLER_BUILD_RENDER)" ON)
option(CRAWLER_BUILD_TESTS "Build the tests (GoogleTest; need the full build)" ON)
option(CRAWLER_BUILD_BENCH "Build the Google Benchmark programs (need the full build)" ON)
option(CRAWLER_BUILD_PYTHON "Build the Python module (pybind11; needs CRAWLER_BUILD_SIM and CRAWLER_BUILD_RENDER)" ON)
if(CRAWLER_BUILD_RENDER AND NOT CRAWLER_BUILD_SIM)
  message(FATAL_ERROR "CRAWLER_BUILD_RENDER=ON needs CRAWLER_BUILD_SIM=ON (the renderer draws a RobotModel)")
endif()
if(CRAWLER_BUILD_APP AND NOT (CRAWLER_BUILD_SIM AND CRAWLER_BUILD_RENDER))
  message(FATAL_ERROR "CRAWLER_BUILD_APP=ON needs CRAWLER_BUILD_SIM=ON and CRAWLER_BUILD_RENDER=ON (or pass -DCRAWLER_BUILD_APP=OFF)")
endif()
set(crawler_full_build OFF)
if(CRAWLER_BUILD_SIM AND CRAWLER_BUILD_RENDER AND CRAWLER_BUILD_APP)
  set(crawler_full_build ON)
endif()
# Shared libraries by default (CMake's BUILD_SHARED_LIBS): a library's private dependencies
# (TBB and pagmo inside crawler_learn, Bullet inside crawler_sim, urdfdom and assimp inside
# crawler_robot, OSMesa inside crawler_render) stay inside its .so, so a consumer of the CMake
# package needs the -dev packages of the public ones only (crawler::learn: Eigen's; see
# cmake/crawler_package.cmake). -DBUILD_SHARED_LIBS=OFF builds static libraries, whose consumers
# link every private dependency too (the package then finds them all). Either way the code is
# position independent: the Python module (and a user's plugin) can link it.
option(BUILD_SHARED_LIBS "Build crawler's libraries as shared libraries" ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed programs and the Python module find the installed libraries relative to themselves
# (bin/ and lib/python3/dist-packages/crawler/ -> lib/), so a prefix can be moved; in the build
# tree CMake's own RPATH points at the build's libraries.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

option(CRAWLER_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; see tests/fuzz/run.sh)" OFF)

# Under ASan, Eigen stops trusting malloc's 16-byte alignment and switches to its own aligned
# allocator, whose blocks plain free() cannot release. libpagmo (not instrumented) allocates and
# frees the Eigen members of its CMA-ES and xNES with plain malloc and free, while our code copies
# and destroys them inline (lib/crawler/peers): every side must use pagmo's scheme. ASan's malloc is
# 16-byte aligned on x86-64 (glibc's is too: that is what Eigen assumes without ASan).
if(CRAWLER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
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
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)  # as for CRAWLER_SANITIZE
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Pagmo REQUIRED)  # lib/crawler/peers: CMA-ES and xNES (Debian 12: pagmo 2.18)
find_package(TBB REQUIRED)    # lib/crawler/learn: parallel episodes (pagmo depends on it too)
if(CRAWLER_BUILD_SIM)
  find_package(PkgConfig REQUIRED)
  # Bullet: the double-precision build, flags and libraries from ONE .pc file (DESIGN.md pitfall).
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
  find_package(urdfdom REQUIRED)
  find_package(tinyxml2 REQUIRED)
  find_package(assimp REQUIRED)  # STL / OBJ meshes in URDFs
endif()

# Warnings for our own targets only (third-party headers come in as SYSTEM).
function(crawler_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion)
  if(CRAWLER_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Our headers are included as "crawler/<module>/<file>.hpp", the names they are installed
# under, so they cannot collide with a user's own "env/env.hpp". That is also where they are in
# the source tree: lib/ is the include root and lib/crawler/<module>/ holds a module's headers
# and sources (as pagmo2 and Pinocchio lay theirs out), so an editor or a code-search tool
# follows every #include without a build.
set(CRAWLER_INCLUDE_DIR ${PROJECT_SOURCE_DIR}/lib)

enable_testing()

# Modules in dependency order: robot <- sim <- env <- {policy, is, ga} <- learn <- io,
# experiment; render <- robot; peers (pagmo) depends on no other module. A module folder
# without a CMakeLists.txt is not built yet.
# lib/crawler/env builds crawler_env (Bullet) only with CRAWLER_BUILD_SIM.
set(CRAWLER_MODULES core env policy is ga peers learn)
if(CRAWLER_BUILD_SIM)
  set(CRAWLER_MODULES core robot sim env policy is ga peers learn io experiment)
endif()
if(CRAWLER_BUILD_RENDER)
  list(APPEND CRAWLER_MODULES render)
endif()
# crawler_add_library(MODULE SOURCES...): the library crawler_MODULE, exported and installed as
# crawler::MODULE, with its headers under include/crawler/MODULE/. It is a component of the CMake
# package (cmake/crawler_package.cmake): its targets file crawler_MODULETargets.cmake is loaded
# only when a consumer asks for it (or for a component that links it). C++17 is a usage
# requirement: a consumer on an older standard compiles crawler's headers as C++17.
include(GNUInstallDirs)
set(CRAWLER_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/crawler)
set(CRAWLER_EXPORTED_TARGETS)
function(crawler_add_library module)
  set(name crawler_${module})
  add_library(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${module})
  add_library(crawler::${module} ALIAS ${name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CRAWLER_INCLUDE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${name} PUBLIC cxx_std_17)
  crawler_warnings(${name})
  install(TARGETS ${name} EXPORT crawler_${module}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT crawler_${module} NAMESPACE crawler:: FILE crawler_${module}Targets.cmake
          DESTINATION ${CRAWLER_INSTALL_CMAKEDIR})
  set_property(GLOBAL APPEND PROPERTY CRAWLER_EXPORTED_TARGETS ${name})
endfunction()
foreach(module ${CRAWLER_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/crawler/${module}/CMakeLists.txt)
    add_subdirectory(lib/crawler/${module})
    set(exclude)
    if(module STREQUAL "env" AND NOT CRAWLER_BUILD_SIM)
      set(exclude PATTERN crawler_env.hpp EXCLUDE)  # CrawlerEnv is not in the core build
    endif()
    install(DIRECTORY lib/crawler/${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/crawler/${module}
            FILES_MATCHING PATTERN "*.hpp" ${exclude})
  endif()
endforeach()

# What the program and the Python module read at run time: robots and assets, installed as
# share/crawler/{robots,assets} (the experiment presets name ../../robots/crawler.urdf).
set(CRAWLER_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/crawler)
if(CRAWLER_BUILD_SIM)
  install(DIRECTORY robots DESTINATION ${CRAWLER_INSTALL_DATADIR})
  install(DIRECTORY assets/experiments assets/gaits assets/policies
          DESTINATION ${CRAWLER_INSTALL_DATADIR}/assets)
endif()

if(CRAWLER_BUILD_APP)
  add_subdirectory(app)
endif()
if(CRAWLER_BUILD_PYTHON)
  if(NOT (CRAWLER_BUILD_SIM AND CRAWLER_BUILD_RENDER))
    message(STATUS "crawler: Python module not built (it needs CRAWLER_BUILD_SIM and CRAWLER_BUILD_RENDER)")
  elseif(CRAWLER_SANITIZE OR CRAWLER_FUZZ)
    message(STATUS "crawler: Python module not built in a sanitizer build (python would need "
                   "LD_PRELOAD of the ASan runtime to load it)")
  else()
    add_subdirectory(python)
  endif()
endif()
if(CRAWLER_BUILD_TESTS)
  if(crawler_full_build)
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  else()
    message(STATUS "crawler: tests not built (they need CRAWLER_BUILD_SIM, _RENDER and _APP)")
  endif()
endif()
if(CRAWLER_BUILD_BENCH AND crawler_full_build)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The CMake package: find_package(crawler [COMPONENTS ...]) gives crawler::core, crawler::learn,
# crawler::env, ...; the components and the packages each needs are read off the targets here.
include(CMakePackageConfigHelpers)
include(cmake/crawler_package.cmake)
configure_package_config_file(cmake/crawlerConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/crawlerConfig.cmake
                              INSTALL_DESTINATION ${CRAWLER_INSTALL_CMAKEDIR}
                              PATH_VARS CRAWLER_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/crawlerConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/crawlerConfig.cmake ${PROJECT_BINARY_DIR}/crawlerConfigVersion.cmake
        DESTINATION ${CRAWLER_INSTALL_CMAKEDIR})
