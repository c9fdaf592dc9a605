# crawler_core: what every module may share and that knows no robot (reading user input files).
add_library(crawler_core input_file.cpp)
target_include_directories(crawler_core PUBLIC ${PROJECT_SOURCE_DIR}/lib)
crawler_warnings(crawler_core)
