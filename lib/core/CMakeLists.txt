# crawler_core: what every module may share and that knows no robot (reading user input files).
crawler_add_library(core input_file.cpp)
