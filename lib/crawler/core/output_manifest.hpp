// An output folder's manifest, DIR/.crawler-manifest: the one file that marks a folder as
// crawler's, and the list of every file and folder a crawler command wrote into it.
//
// It is written *first* (before any output: a killed command's folder is still known as
// crawler's) and each output is recorded *before* it is created (a killed command's half-written
// files are listed too), so `--force` can remove exactly what crawler wrote and nothing else: a
// user's thesis.txt beside a run, the URDF a run trains on, stay. "complete" is appended when the
// command ended. The manifest is locked (flock) by the command writing the folder for as long as
// it runs: a second command on the same folder fails at once instead of mixing its files in.
//
// Format (text, one entry a line; paths relative to DIR, '\\' and newlines escaped):
//   crawler output manifest 1
//   command train
//   wrote options.toml
//   wrote policy.json
//   complete
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace crawler::core {

inline constexpr const char* kManifestName = ".crawler-manifest";

// A manifest that is not one, or a folder in use by another command: the user's to resolve
// (exit 2). A system call that fails (cannot create, open, read or lock: a read-only or full
// disk) throws core::OutputFileError instead (exit 1), as every other write does.
class ManifestError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ManifestInfo {
  std::string command;             // the command that wrote the folder ("train")
  std::vector<std::string> wrote;  // relative paths, in the order they were first written
  bool complete = false;           // the command ended (successfully or with an error it reported)
};

// The manifest of DIR, or nothing when DIR has none. Throws ManifestError naming the file when
// it exists but is not a crawler manifest.
std::optional<ManifestInfo> readManifest(const std::filesystem::path& dir);

// A command's hold on its output folder. While a claim is active, every output written under its
// folder through writeFileAtomic / noteOutput is recorded in the manifest before it is created.
// One active claim per process (a command writes one folder).
class OutputFolderClaim {
 public:
  // Locks DIR's manifest (creating DIR and the manifest if needed; a new manifest is created
  // locked, so no other process ever sees it unlocked). Throws ManifestError when another process
  // holds it ("in use by another crawler command") or it cannot be created.
  static std::unique_ptr<OutputFolderClaim> lock(const std::filesystem::path& dir);
  ~OutputFolderClaim();
  OutputFolderClaim(const OutputFolderClaim&) = delete;
  OutputFolderClaim& operator=(const OutputFolderClaim&) = delete;

  // What the manifest held when the lock was taken (nothing for a new one).
  const std::optional<ManifestInfo>& previous() const { return previous_; }
  // Removes exactly the files (and their `.tmp` twins) and then the emptied folders the previous
  // manifest lists; entries that leave DIR (absolute, '..') are never followed. Returns the paths
  // it could not remove, each with the reason.
  std::vector<std::string> removePrevious();
  // Starts a new manifest for `command` (fresh: the old list is dropped), or, with `resume`,
  // keeps the old list and appends to it. Then makes this the process's active claim.
  void start(const std::string& command, bool resume);
  // Appends "complete".
  void complete();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  OutputFolderClaim(std::filesystem::path dir, int fd);
  void append(const std::string& line);
  friend void noteOutput(const std::filesystem::path& path);

  std::filesystem::path dir_;  // absolute, normal
  int fd_;
  std::optional<ManifestInfo> previous_;
  std::vector<std::string> noted_;  // sorted: what is recorded already
};

// Records PATH in the active claim's manifest when PATH lies in its folder (a file or a folder
// about to be created; its parents inside the folder are recorded too). Thread-safe; nothing when
// no claim is active. Throws OutputFileError when the manifest cannot be written.
void noteOutput(const std::filesystem::path& path);

}  // namespace crawler::core
