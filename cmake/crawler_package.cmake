# The components of the CMake package (included by the top CMakeLists.txt after every library):
# one per library crawler_MODULE, named MODULE. For each, read off its target: the components it
# links (PUBLIC or PRIVATE: their targets are loaded with it) and the packages a consumer must
# find for it, written into crawlerConfig.cmake (CRAWLER_PACKAGE_COMPONENTS), which finds the
# packages of the components a consumer asks for and no others. A shared library (the default)
# needs its consumers to find only its PUBLIC packages (those its headers include or its
# interface names: Eigen); its PRIVATE ones (TBB, pagmo, Bullet, urdfdom, ...) are resolved by the
# .so itself at run time. A static library's consumers link all of them. A library that links
# something not named here stops the configuration: say which package provides it.
#
# Every component a build of crawler may have (CRAWLER_BUILD_SIM / _RENDER decide which are built).
set(CRAWLER_ALL_COMPONENTS core env_core policy is ga peers learn robot sim env io experiment render)

get_property(crawler_package_targets GLOBAL PROPERTY CRAWLER_EXPORTED_TARGETS)
set(CRAWLER_PACKAGE_MODULES)  # the built components, in dependency order
set(CRAWLER_PACKAGE_COMPONENTS "")
foreach(target IN LISTS crawler_package_targets)
  string(REGEX REPLACE "^crawler_" "" module "${target}")
  if(NOT module IN_LIST CRAWLER_ALL_COMPONENTS)
    message(FATAL_ERROR "crawler: add the component '${module}' to CRAWLER_ALL_COMPONENTS (cmake/crawler_package.cmake)")
  endif()
  get_target_property(libs ${target} LINK_LIBRARIES)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "SHARED_LIBRARY")
    get_target_property(public ${target} INTERFACE_LINK_LIBRARIES)
  else()
    set(public ${libs})
  endif()
  set(needs)
  set(finds)
  foreach(lib IN LISTS libs)
    if(lib MATCHES "^crawler_(.+)$")
      if(NOT CMAKE_MATCH_1 IN_LIST CRAWLER_PACKAGE_MODULES)
        message(FATAL_ERROR "crawler: ${target} links crawler_${CMAKE_MATCH_1}, made after it: "
                            "the package loads components in the order they are made")
      endif()
      list(APPEND needs ${CMAKE_MATCH_1})
    elseif(lib MATCHES "^(Eigen3|TBB|Pagmo|tinyxml2|assimp|nlohmann_json|GIF|Threads)::")
      if(lib IN_LIST public)
        list(APPEND finds ${CMAKE_MATCH_1})
      endif()
    elseif(lib MATCHES "^PkgConfig::(BULLET|OSMESA|PNG)$")
      if(lib IN_LIST public)
        list(APPEND finds ${CMAKE_MATCH_1})
      endif()
    elseif(lib MATCHES "urdfdom|console_bridge")  # ${urdfdom_LIBRARIES}: library files
      if(lib IN_LIST public)
        list(APPEND finds urdfdom)
      endif()
    else()
      message(FATAL_ERROR "crawler: ${target} links '${lib}': name the package it comes from in "
                          "cmake/crawler_package.cmake and cmake/crawlerConfig.cmake.in")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES needs)
  list(REMOVE_DUPLICATES finds)
  string(APPEND CRAWLER_PACKAGE_COMPONENTS
         "set(_crawler_${module}_needs ${needs})\nset(_crawler_${module}_finds ${finds})\n")
  list(APPEND CRAWLER_PACKAGE_MODULES ${module})
endforeach()
