# crawler_core: what every module may share and that knows no robot: the random engine and its
# named seed streams, the Episode record, exact binary I/O, sample statistics, reading user input
# files and writing output files atomically.
crawler_add_library(core input_file.cpp output_file.cpp output_manifest.cpp output_folder.cpp binary_io.cpp fields.cpp
                    number_text.cpp)
target_link_libraries(crawler_core PUBLIC Eigen3::Eigen)
