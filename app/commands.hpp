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
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "crawler/core/output_folder.hpp"
#include "crawler/core/fields.hpp"

#include "crawler/env/crawler_env.hpp"
#include "crawler/learn/fault_rule.hpp"
#include "policy_file.hpp"

namespace crawler::app {

// Bad input from the user (a broken file, a bad value): one line, exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The one rule of every numeric option, flags and options files alike (core/number_text.hpp:
// decimal only, integers without fraction or exponent, spaces around accepted, range-checked).
// Each is a CLI11 transform: it rewrites the text in canonical decimal before CLI11 converts it,
// so CLI11's own reading (which takes "02000" as octal and "0x10" as hex) never sees the text
// as written. Use the one that matches the option's variable.
CLI::Validator wholeInRange(std::int64_t lo, std::int64_t hi);  // integer variables
CLI::Validator realInRange(double lo, double hi);               // floating-point variables
CLI::Validator unsignedInteger();  // a whole number in [0, 2^64 - 1] (seeds)
// A numeric field's flag (core/fields.hpp): an int field's rule or a double field's, its range.
CLI::Validator fieldInRange(const core::FieldSpec& spec, bool integer);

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

// The output-folder policy (core/output_folder.hpp), with the program's flag names.
using core::OutputFolder;
using core::completeOutputFolder;
using core::outputFolderOwner;
OutputFolder prepareOutputFolder(const std::string& out, const std::string& command, bool resumable,
                                 bool resume, bool force,
                                 const std::vector<std::pair<std::string, std::string>>& inputs);
// The (flag, path) of every option of `cmd` (and the --options file) naming an existing file or
// folder, --out aside: what prepareOutputFolder must not clear.
std::vector<std::pair<std::string, std::string>> commandInputs(const CLI::App& cmd);
// SIGINT / SIGTERM: after catchInterrupts(), the first one only sets interruptSignal() (the
// signal number; 0 = none), which a long command polls between iterations to save its state and
// throw Interrupted; a second one ends the program at once (default action). main() prints
// Interrupted's one line on stderr and exits 128 + signal (130 for Ctrl-C).
void catchInterrupts();
int interruptSignal();
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

// --policy-class NAME on train and search: a class of policy/policy.hpp's registry (help lists
// each with its parameter count formula). Not --policy: eval and render take that for a file.
void addPolicyClassFlag(CLI::App& cmd, std::string& name);
const policy::PolicyClass& policyClassOf(const std::string& name);

// The fault rule: learn/fault_rule.hpp (learn::mostFaulted, learn::faultMessage).

// The flag of a field or setting: "--" + its name with '-' for '_' (episode_steps ->
// --episode-steps).
std::string flagOf(const std::string& field);

// The env flags of every command that builds an env from scratch (train, search, gait): one
// per CrawlerEnvConfig field (--physics-hz, --reward, --reach-link, ...; the same names as the
// experiment config's "env" object and the Python keywords), plus --target X,Y,Z for the
// reach_x/y/z fields. Recorded in policy.json ("env_config"); eval and render replay that.
struct EnvFlags {
  struct Flag {
    std::string name, value;  // the field's name; the value as given ("" = not given)
    CLI::Option* option = nullptr;
  };
  std::vector<Flag> flags;
  std::string target;  // --target X,Y,Z
};
void addEnvFlags(CLI::App& cmd, EnvFlags& flags);
// The defaults with every given flag set (InputError naming the flag); the effective values
// become the options' defaults, so options.toml records the whole env.
env::CrawlerEnvConfig envConfigFrom(const EnvFlags& flags);

// The robot flags of every command that loads a URDF: how it is loaded (robot::LoadOptions),
// recorded in policy.json ("robot") and replayed from there by eval, render and --resume.
struct RobotFlags {
  std::vector<std::string> package_paths, touch_links;
  bool fixed_base = false, floating_base = false;
};
void addRobotFlags(CLI::App& cmd, RobotFlags& flags);
io::RobotSpec robotSpec(const RobotFlags& flags);
// The spec a policy is replayed with: the policy file's, with the command's package paths
// searched first; a --touch-link or base flag that contradicts it is an InputError naming both.
io::RobotSpec replaySpec(const RobotFlags& flags, const PolicyFile& pf,
                         const std::string& policy_path);
std::shared_ptr<const robot::RobotModel> loadRobot(const std::string& urdf,
                                                   const io::RobotSpec& spec);
// The env a policy was trained in (policy.json's "env_config"; the defaults for older files).
env::CrawlerEnvConfig replayEnvConfig(const PolicyFile& pf, const std::string& policy_path);
// One note line when the loader adjusted the file, one warning when the robot has no sensor.
void warnAboutRobot(const robot::RobotModel& model);

// --force (command line only: an options file that repeats a run must not clear folders).
void addForceFlag(CLI::App& cmd, bool& force);

}  // namespace crawler::app
