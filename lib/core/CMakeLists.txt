# crawler_core: what every module may share and that knows no robot (reading user input files).
add_library(crawler_core input_file.cpp)
target_include_directories(crawler_core PUBLIC ${CRAWLER_INCLUDE_DIR})
crawler_warnings(crawler_core)
