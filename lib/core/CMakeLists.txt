# crawler_core: what every module may share and that knows no robot (reading user input files, writing output files atomically).
add_library(crawler_core input_file.cpp output_file.cpp)
target_include_directories(crawler_core PUBLIC ${CRAWLER_INCLUDE_DIR})
crawler_warnings(crawler_core)
