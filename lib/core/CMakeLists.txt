# crawler_core: what every module may share and that knows no robot (reading user input files,
# writing output files atomically).
crawler_add_library(core input_file.cpp output_file.cpp)
