crawler_test(core_input_file_test SOURCES input_file_test.cpp LIBS crawler_core)
crawler_test(core_output_file_test SOURCES output_file_test.cpp LIBS crawler_core)
crawler_test(core_random_test SOURCES random_test.cpp LIBS crawler_core)
