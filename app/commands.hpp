// Subcommands of the `crawler` program. Each cmd_<name>.cpp registers one on the CLI11 app and
// runs it; main.cpp maps errors to exit codes (0 ok, 2 bad input or usage, 1 internal failure).
#pragma once

#include <stdexcept>

#include <CLI/CLI.hpp>

namespace crawler::app {

// Bad input from the user (a broken file, a bad value): one line, exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void addInspectCommand(CLI::App& app);
void addGaitCommand(CLI::App& app);
void addTrainCommand(CLI::App& app);
void addExperimentCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);

}  // namespace crawler::app
