// Output folders: the policy of every command that writes one (the program's train, eval,
// render, search and experiment; Python's train(out=)).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace crawler::core {

// A folder that cannot be used as asked: the user's to resolve (exit 2 in the program).
class OutputFolderError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// How the messages name the choices (the program's flags; Python's keywords).
struct FolderNames {
  std::string out = "--out", resume = "--resume", force = "--force";
};

// The output-folder policy, the same for every command that writes a folder (--out). A folder
// is crawler's when it holds a manifest (core/output_manifest.hpp), written before any output and
// listing every file the command writes, each before it is created; the command holds a lock on
// it until it exits, so a second command on the same folder fails at once.
//  - a missing or empty folder is used (created);
//  - with --resume (commands that can resume: `resumable`), the folder must hold this command's
//    own output (its manifest, or for a run from before manifests its options.toml, names it);
//  - any other non-empty folder is refused, unless --force is given and the folder has a
//    manifest: then exactly the files it lists (and the folders they emptied) are removed, and
//    nothing else. --force is refused when the folder holds one of `inputs` (flag, path): a run
//    never deletes what it reads.
// So one command never writes into another's folder, old files never sit beside new ones, and
// --force cannot delete a user's files by a typo in --out. Throws OutputFolderError naming the
// folder and what to do. Called before anything is written.
enum class OutputFolder { Created, Reused, Resumed };
OutputFolder prepareOutputFolder(const std::string& out, const std::string& command, bool resumable,
                                 bool resume, bool force,
                                 const std::vector<std::pair<std::string, std::string>>& inputs,
                                 const FolderNames& names = {});
// Appends "complete" to the manifest of the folder this process claimed (at a command's end).
void completeOutputFolder();
// Lets go of the folder this process claimed (its lock), e.g. when a Python train() ends.
void releaseOutputFolder();
// The command whose options.toml is in `dir` ("train"), or "" when there is none.
std::string outputFolderOwner(const std::filesystem::path& dir);

}  // namespace crawler::core
