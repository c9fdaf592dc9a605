// The program's side of the output-folder policy (core/output_folder.hpp): its flags.
#include <filesystem>
#include <string>
#include <system_error>

#include "commands.hpp"

namespace crawler::app {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> commandInputs(const CLI::App& cmd) {
  std::vector<std::pair<std::string, std::string>> inputs;
  std::vector<const CLI::Option*> options = cmd.get_options();
  if (cmd.get_parent() && cmd.get_parent()->get_config_ptr())
    options.push_back(cmd.get_parent()->get_config_ptr());
  for (const CLI::Option* opt : options) {
    if (opt->get_name() == "--out") continue;
    for (const std::string& value : opt->results()) {
      std::error_code ec;
      if (!value.empty() && fs::exists(value, ec)) inputs.emplace_back(opt->get_name(), value);
    }
  }
  return inputs;
}

OutputFolder prepareOutputFolder(const std::string& out, const std::string& command, bool resumable,
                                 bool resume, bool force,
                                 const std::vector<std::pair<std::string, std::string>>& inputs) {
  return core::prepareOutputFolder(out, command, resumable, resume, force, inputs);
}

void addForceFlag(CLI::App& cmd, bool& force) {
  cmd.add_flag("--force", force,
               "replace the output of an earlier crawler command in --out: the files its manifest "
               "(.crawler-manifest) lists are removed first, and nothing else; refused when --out "
               "holds one of this command's inputs")
      ->configurable(false);
}

}  // namespace crawler::app
