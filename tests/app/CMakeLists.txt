# Tests that run the real `crawler` program as a user would: exit codes, stderr, no signal, no hang.
if(TARGET crawler)
  crawler_test(cli_bad_input_test SOURCES cli_bad_input_test.cpp)
  target_compile_definitions(cli_bad_input_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(cli_bad_input_test crawler)
endif()
