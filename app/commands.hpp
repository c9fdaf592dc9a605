// Subcommands of the `crawler` program. Each cmd_<name>.cpp registers one on the CLI11 app and
// runs it; main.cpp maps errors to exit codes (0 ok, 2 bad input or usage, 1 internal failure).
//
// Every option of every subcommand can also come from an options file (`crawler --options
// FILE.toml SUBCOMMAND ...`, CLI11's TOML-style config: a [SUBCOMMAND] section of
// `long-option-name = value` lines); flags given on the command line override the file. Each
// command that writes an output folder writes DIR/options.toml (optionsToml) there, which can be
// fed back with --options to repeat the run.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace crawler::app {

// Bad input from the user (a broken file, a bad value): one line, exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The one check of every numeric option, flags and options files alike (CLI11 runs validators
// on the text before converting it): a finite number in [lo, hi]. NaN and infinities are
// refused (they pass CLI::Range: every comparison with NaN is false), and so is a negative value
// for an unsigned option, which CLI11 would otherwise wrap around (-1 -> 2^64 - 1).
CLI::Validator inRange(double lo, double hi);
// A whole number in [0, 2^64 - 1], given as digits (seeds).
CLI::Validator unsignedInteger();

// The folder of the shipped robots/ and assets/: PREFIX/share/crawler beside an installed
// program, else the source tree the program was built from.
const std::filesystem::path& dataDir();
// `path` when it exists (or is absolute, or is not in dataDir() either), else dataDir()/path:
// shipped files by their names in the source tree ("robots/crawler.urdf") from any folder.
std::string dataPath(const std::string& path);
// A transform applying dataPath to an option's value (--urdf, --gait, --policy, ...).
CLI::Validator dataFile();

void addInspectCommand(CLI::App& app);
void addGaitCommand(CLI::App& app);
void addTrainCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addExperimentCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addSearchCommand(CLI::App& app);

// The program version: project version and `git describe` of the source tree when it was
// configured.
const char* programVersion();
// The command line this process was started with, shell-quoted where needed.
const std::string& commandLine();

// Every option of subcommand `cmd` with its effective value (command line, else options file,
// else default): a TOML [cmd] section that `crawler --options FILE` reads back, headed by
// comments with the version and command line. Options without a value (an empty string or
// list) are written as comments.
std::string optionsToml(const CLI::App& cmd);
// The same values as a JSON object (flags as booleans, numbers as numbers, lists as arrays).
nlohmann::json optionsJson(const CLI::App& cmd);
// DIR/options.toml, atomically.
void writeOptionsFile(const std::filesystem::path& dir, const CLI::App& cmd);

}  // namespace crawler::app
