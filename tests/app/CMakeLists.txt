# Tests that run the real `crawler` program as a user would: exit codes, stderr, no signal, no hang.
if(TARGET crawler)
  crawler_test(cli_bad_input_test SOURCES cli_bad_input_test.cpp)
  target_compile_definitions(cli_bad_input_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(cli_bad_input_test crawler)

  # SIGKILL during `crawler train`, then --resume: exact, nothing half-written (reads the
  # checkpoint and policy.json itself, hence crawler_learn and nlohmann-json)
  find_package(nlohmann_json REQUIRED)
  crawler_test(kill_resume_test SOURCES kill_resume_test.cpp
               LIBS crawler_learn nlohmann_json::nlohmann_json)
  target_compile_definitions(kill_resume_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(kill_resume_test crawler)
endif()
