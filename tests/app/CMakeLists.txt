# Tests that run the real `crawler` program as a user would: exit codes, stderr, no signal, no hang.
# Every one runs it through run_crawler.hpp (pipes or a pseudo-terminal: forkpty, libutil).
if(TARGET crawler)
  crawler_test(cli_bad_input_test SOURCES cli_bad_input_test.cpp LIBS util)
  target_compile_definitions(cli_bad_input_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(cli_bad_input_test crawler)

  # SIGKILL during `crawler train`, then --resume: exact, nothing half-written (reads the
  # checkpoint and policy.json itself, hence crawler_learn and nlohmann-json)
  find_package(nlohmann_json REQUIRED)
  crawler_test(kill_resume_test SOURCES kill_resume_test.cpp
               LIBS crawler_learn nlohmann_json::nlohmann_json util)
  target_compile_definitions(kill_resume_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(kill_resume_test crawler)

  # Exit codes and one-line errors, crawler eval, --options files and options.toml round trips,
  # the training progress line on a pipe and on a pseudo-terminal
  crawler_test(cli_exit_test SOURCES cli_exit_test.cpp LIBS util nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_exit_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(cli_exit_test crawler)

  # Budgets, output folders, options round trips, faults, gait headers, full disks, Ctrl-C
  crawler_test(cli_robustness_test SOURCES cli_robustness_test.cpp
               LIBS nlohmann_json::nlohmann_json util)
  target_compile_definitions(cli_robustness_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(cli_robustness_test crawler)

  # `crawler render --gif`: the GIF read back by a parser of its own; bad input
  crawler_test(cli_gif_test SOURCES cli_gif_test.cpp LIBS util)
  target_compile_definitions(cli_gif_test PRIVATE CRAWLER_EXE="$<TARGET_FILE:crawler>")
  add_dependencies(cli_gif_test crawler)
endif()
