// The output-folder policy of every command that writes one (train, eval, render, search,
// experiment): see commands.hpp.
#include <filesystem>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "crawler/core/input_file.hpp"

namespace crawler::app {

namespace fs = std::filesystem;

std::string outputFolderOwner(const fs::path& dir) {
  std::string text;
  try {
    text = core::readInputFile((dir / "options.toml").string(), 1u << 20);
  } catch (const core::InputFileError&) {
    return {};
  }
  // optionsToml() writes exactly one section, named after the command: "[train]"
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end == std::string::npos ? end : end - at);
    if (line.size() > 2 && line.front() == '[' && line.back() == ']')
      return line.substr(1, line.size() - 2);
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return {};
}

OutputFolder prepareOutputFolder(const std::string& out, const std::string& command,
                                 bool resumable, bool resume, bool force) {
  const fs::path dir(out);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(fs::status(dir, ec)))
    throw InputError(out + ": exists and is not a folder; choose another --out");
  bool empty = true;
  if (fs::exists(st)) {
    fs::directory_iterator it(dir, ec);
    if (ec) throw InputError(out + ": cannot read the output folder: " + ec.message());
    empty = it == fs::directory_iterator();
  }
  if (resume) {
    if (!resumable) throw InputError(command + " cannot resume");  // not offered by the command
    const std::string owner = empty ? std::string() : outputFolderOwner(dir);
    if (owner != command)
      throw InputError(out + (empty ? std::string(": nothing to resume (no such run)")
                              : owner.empty()
                                  ? std::string(": holds no crawler output to resume")
                                  : ": holds the output of `crawler " + owner + "`, not of " +
                                        command + ": nothing to resume"));
    return OutputFolder::Resumed;
  }
  if (!empty) {
    const std::string owner = outputFolderOwner(dir);
    if (owner.empty())
      throw InputError(out + ": the folder is not empty and holds no crawler output (no "
                             "options.toml); choose another --out" +
                       std::string(force ? " (--force clears only crawler output folders)" : ""));
    if (!force)
      throw InputError(out + ": the folder is not empty (it holds the output of `crawler " + owner +
                       "`): " +
                       (resumable && owner == command ? "pass --resume to continue that run, " : "") +
                       "pass --force to replace it, or choose another --out");
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      fs::remove_all(e.path(), ec);
      if (ec) throw InputError(e.path().string() + ": cannot clear it for --force: " + ec.message());
    }
    if (ec) throw InputError(out + ": cannot clear it for --force: " + ec.message());
  }
  const bool existed = fs::exists(st);
  fs::create_directories(dir, ec);
  if (ec) throw InputError(out + ": cannot create the output folder: " + ec.message());
  return existed ? OutputFolder::Reused : OutputFolder::Created;
}

void addForceFlag(CLI::App& cmd, bool& force) {
  cmd.add_flag("--force", force,
               "replace the output of an earlier crawler command in --out (the folder is cleared "
               "first; a folder without crawler output is never cleared)")
      ->configurable(false);
}

}  // namespace crawler::app
