# The Python module `crawler` (pybind11): build/python/crawler/ holds __init__.py and the
# extension _crawler*.so; PYTHONPATH=build/python makes `import crawler` work.
#
# The interpreter: Debian's /usr/bin/python3 when it exists (where python3-numpy and
# python3-pytest install), not whatever python3 comes first on PATH; pass
# -DPython_EXECUTABLE=... to choose another (numpy and pybind11 must match it).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the crawler module")
endif()
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
message(STATUS "crawler: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")

# NO_EXTRAS: no LTO (pybind11's default in Release; its link runs serially and the module only
# forwards calls) and no stripping.
pybind11_add_module(crawler_python MODULE NO_EXTRAS src/module.cpp)
set_target_properties(crawler_python PROPERTIES OUTPUT_NAME _crawler
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/crawler)
# TBB: VectorEnv steps its envs at once on an arena of its own (src/module.cpp)
target_link_libraries(crawler_python PRIVATE crawler_env crawler_learn crawler_io crawler_render TBB::tbb)
crawler_warnings(crawler_python)
# The package's pure-Python part beside the extension, copied whenever it changes (a build
# step of its own: a change to __init__.py alone relinks nothing).
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/python/crawler)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/crawler/__init__.py
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different
                           ${CMAKE_CURRENT_SOURCE_DIR}/crawler/__init__.py
                           ${PROJECT_BINARY_DIR}/python/crawler/__init__.py
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/crawler/__init__.py)
add_custom_target(crawler_python_files ALL DEPENDS ${PROJECT_BINARY_DIR}/python/crawler/__init__.py)
add_dependencies(crawler_python crawler_python_files)
set(CRAWLER_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

# Installed as PREFIX/lib/python3/dist-packages/crawler (Debian's layout; PYTHONPATH=that).
set(CRAWLER_INSTALL_PYTHONDIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/crawler)
# crawler.DATA_DIR (robots/, assets/), as app/data_dir.cpp finds the program's: PREFIX/share/crawler
# beside the installed module (this relative path from its folder, so a relocated prefix works),
# else this source tree. crawler.__version__: the project's version.
file(RELATIVE_PATH crawler_data_from_module ${CMAKE_INSTALL_PREFIX}/${CRAWLER_INSTALL_PYTHONDIR}
     ${CMAKE_INSTALL_PREFIX}/${CRAWLER_INSTALL_DATADIR})
target_compile_definitions(crawler_python PRIVATE CRAWLER_PYTHON_VERSION="${PROJECT_VERSION}"
                                                  CRAWLER_DATA_FROM_MODULE="${crawler_data_from_module}"
                                                  CRAWLER_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}")
file(RELATIVE_PATH crawler_libdir_from_module ${CMAKE_INSTALL_PREFIX}/${CRAWLER_INSTALL_PYTHONDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(crawler_python PROPERTIES INSTALL_RPATH "$ORIGIN/${crawler_libdir_from_module}")
install(TARGETS crawler_python LIBRARY DESTINATION ${CRAWLER_INSTALL_PYTHONDIR})
install(FILES crawler/__init__.py DESTINATION ${CRAWLER_INSTALL_PYTHONDIR})
