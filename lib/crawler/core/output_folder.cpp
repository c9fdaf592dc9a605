#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "crawler/core/output_folder.hpp"

#include "crawler/core/input_file.hpp"
#include "crawler/core/output_file.hpp"
#include "crawler/core/output_manifest.hpp"

namespace crawler::core {

namespace fs = std::filesystem;

std::string outputFolderOwner(const fs::path& dir) {
  std::string text;
  try {
    text = readInputFile((dir / "options.toml").string(), 1u << 20);
  } catch (const InputFileError&) {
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

namespace {

// The claim on the folder this process writes (one a process): held, and so locked, until exit.
std::unique_ptr<OutputFolderClaim> g_claim;

bool within(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  const fs::path d = fs::weakly_canonical(fs::absolute(dir), ec);
  const fs::path rel = p.lexically_relative(d);
  return !rel.empty() && *rel.begin() != "..";
}

std::unique_ptr<OutputFolderClaim> claimFolder(const std::string& out) {
  try {
    return OutputFolderClaim::lock(out);
  } catch (const ManifestError& e) {
    throw OutputFolderError(e.what());
  }
}

}  // namespace

static OutputFolder prepareImpl(const std::string& out, const std::string& command, bool resumable,
                                bool resume, bool force,
                                const std::vector<std::pair<std::string, std::string>>& inputs,
                                const FolderNames& names) {
  const fs::path dir(out);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(fs::status(dir, ec)))
    throw OutputFolderError(out + ": exists and is not a folder; choose another " + names.out);
  if (resume && !resumable) throw OutputFolderError(command + " cannot resume");  // not offered
  const bool existed = fs::exists(st);
  bool empty = true, has_manifest = false;
  if (existed) {
    fs::directory_iterator it(dir, ec);
    if (ec) throw OutputFolderError(out + ": cannot read the output folder: " + ec.message());
    for (; it != fs::directory_iterator(); ++it) {
      if (it->path().filename() == kManifestName)
        has_manifest = true;
      else
        empty = false;
    }
  }
  const char* manifest = kManifestName;
  if (!has_manifest && !empty) {
    // no manifest: not crawler's, or written by a crawler from before manifests (options.toml)
    const std::string owner = outputFolderOwner(dir);
    if (resume && owner == command) {
      g_claim = claimFolder(out);
      g_claim->start(command, true);
      return OutputFolder::Resumed;
    }
    if (resume)
      throw OutputFolderError(out + (owner.empty()
                                         ? std::string(": holds no crawler output to resume")
                                         : ": holds the output of `crawler " + owner +
                                               "`, not of " + command + ": nothing to resume"));
    if (owner.empty())
      throw OutputFolderError(
          out + ": the folder is not empty and holds no crawler output (no " + manifest +
          "); choose another " + names.out +
          std::string(force ? " (" + names.force + " clears only what crawler wrote)" : ""));
    throw OutputFolderError(
        out + ": the folder is not empty (it holds the output of an older `crawler " + owner +
        "`, without a " + manifest +
        "): " + std::string(force ? names.force + " removes only files a manifest lists: " : "") +
        "remove its files yourself or choose another " + names.out);
  }
  if (resume && empty && !has_manifest)
    throw OutputFolderError(out + ": nothing to resume (no such run)");
  g_claim = claimFolder(out);  // "in use by another crawler command" when locked
  const std::optional<core::ManifestInfo>& prev = g_claim->previous();
  const std::string owner = prev ? prev->command : std::string();
  if (resume) {
    if (empty || owner.empty()) throw OutputFolderError(out + ": nothing to resume (no such run)");
    if (owner != command)
      throw OutputFolderError(out + ": holds the output of `crawler " + owner + "`, not of " +
                              command + ": nothing to resume");
    g_claim->start(command, true);
    return OutputFolder::Resumed;
  }
  if (!empty) {
    if (!force)
      throw OutputFolderError(
          out + ": the folder is not empty (it holds the output of `crawler " + owner + "`): " +
          (resumable && owner == command ? "pass " + names.resume + " to continue that run, "
                                         : std::string()) +
          "pass " + names.force + " to replace it, or choose another " + names.out);
    for (const auto& [flag, path] : inputs)
      if (within(path, dir))
        throw OutputFolderError(out + ": " + names.force +
                                " would clear the folder that holds this command's input " + path +
                                " (" + flag + "); choose another " + names.out);
    const std::vector<std::string> failed = g_claim->removePrevious();
    if (!failed.empty())
      throw OutputFolderError(failed.front() + ": cannot clear it for " + names.force);
  }
  g_claim->start(command, false);
  return existed ? OutputFolder::Reused : OutputFolder::Created;
}

OutputFolder prepareOutputFolder(const std::string& out, const std::string& command, bool resumable,
                                 bool resume, bool force,
                                 const std::vector<std::pair<std::string, std::string>>& inputs,
                                 const FolderNames& names) {
  try {
    return prepareImpl(out, command, resumable, resume, force, inputs, names);
  } catch (...) {
    g_claim.reset();  // a folder refused is not held: its lock is let go at once
    throw;
  }
}

void completeOutputFolder() {
  if (!g_claim) return;
  try {
    g_claim->complete();
  } catch (const OutputFileError&) {
    // the command's own outputs are written; a manifest without "complete" only says so
  }
}

void releaseOutputFolder() {
  g_claim.reset();
}

}  // namespace crawler::core
