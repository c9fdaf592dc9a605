# cmake -DSOURCE_DIR=<repo> -P check_includes.cmake
# Every quoted #include of the project names a file of the repository, read from the source alone
# (no build step, no generated link): relative to the including file, or from one of the include
# roots the build gives (lib/ for the library, tests/ for the tests, app/ for the program).
# Fails listing every include that names no file.
if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_includes.cmake: pass -DSOURCE_DIR=<repository>")
endif()
file(GLOB_RECURSE sources LIST_DIRECTORIES false
     ${SOURCE_DIR}/lib/*.hpp ${SOURCE_DIR}/lib/*.cpp ${SOURCE_DIR}/lib/*.inc
     ${SOURCE_DIR}/app/*.hpp ${SOURCE_DIR}/app/*.cpp
     ${SOURCE_DIR}/tests/*.hpp ${SOURCE_DIR}/tests/*.cpp
     ${SOURCE_DIR}/python/*.hpp ${SOURCE_DIR}/python/*.cpp
     ${SOURCE_DIR}/bench/*.hpp ${SOURCE_DIR}/bench/*.cpp)
set(roots ${SOURCE_DIR}/lib ${SOURCE_DIR}/tests ${SOURCE_DIR}/app)
set(missing)
set(checked 0)
foreach(source ${sources})
  file(STRINGS ${source} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  get_filename_component(here ${source} DIRECTORY)
  foreach(line ${lines})
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" name "${line}")
    math(EXPR checked "${checked} + 1")
    set(found OFF)
    foreach(root ${here} ${roots})
      if(EXISTS ${root}/${name} AND NOT IS_DIRECTORY ${root}/${name})
        set(found ON)
        break()
      endif()
    endforeach()
    if(NOT found)
      file(RELATIVE_PATH where ${SOURCE_DIR} ${source})
      list(APPEND missing "${where}: #include \"${name}\" names no file of the repository")
    endif()
  endforeach()
endforeach()
if(checked LESS 100)
  message(FATAL_ERROR "check_includes.cmake: only ${checked} includes found under ${SOURCE_DIR}: wrong folder?")
endif()
if(missing)
  list(JOIN missing "\n" text)
  message(FATAL_ERROR "${text}")
endif()
message(STATUS "${checked} includes, each names a file of the repository")
