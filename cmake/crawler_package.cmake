# The components of the CMake package (included by the top CMakeLists.txt after every library):
# one per library crawler_MODULE, named MODULE. For each, read off its target: the components it
# links (PUBLIC or PRIVATE: the libraries are static, so a consumer links them all) and the
# packages they come from, written into crawlerConfig.cmake (CRAWLER_PACKAGE_COMPONENTS), which
# finds the packages of the components a consumer asks for and no others. A library that links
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
      list(APPEND finds ${CMAKE_MATCH_1})
    elseif(lib MATCHES "^PkgConfig::(BULLET|OSMESA|PNG)$")
      list(APPEND finds ${CMAKE_MATCH_1})
    elseif(lib MATCHES "urdfdom|console_bridge")  # ${urdfdom_LIBRARIES}: library files
      list(APPEND finds urdfdom)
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
