find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# The `crawler` program: main.cpp wires one cmd_<name>.cpp per subcommand.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(crawler ${app_sources})
target_include_directories(crawler PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CRAWLER_INCLUDE_DIR})
set(app_libs)
foreach(lib crawler_core crawler_robot crawler_env crawler_policy crawler_learn crawler_io crawler_render crawler_experiment
            crawler_experiment_mpi)
  if(TARGET ${lib})
    list(APPEND app_libs ${lib})
  endif()
endforeach()
target_link_libraries(crawler PRIVATE ${app_libs} CLI11::CLI11 nlohmann_json::nlohmann_json)
# Robots and assets (data_dir.cpp): PREFIX/share/crawler beside an installed program, else this
# source tree.
file(RELATIVE_PATH crawler_data_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CRAWLER_INSTALL_DATADIR})
target_compile_definitions(crawler PRIVATE CRAWLER_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
                                           CRAWLER_DATA_FROM_BIN="${crawler_data_from_bin}")
install(TARGETS crawler RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The version in output files: project version and `git describe` of the tree at configure time.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE crawler_git_describe
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(crawler_git_describe)
  set(crawler_version "${PROJECT_VERSION} (git ${crawler_git_describe} at configure time)")
else()
  set(crawler_version "${PROJECT_VERSION}")
endif()
target_compile_definitions(crawler PRIVATE CRAWLER_VERSION="${crawler_version}")
crawler_warnings(crawler)
