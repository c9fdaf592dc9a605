// Writing an output file (checkpoint, curve, policy, options, PNG, summary): the one atomic
// write of the program. The bytes go to PATH.tmp, which is renamed over PATH only when every
// byte was written and the file closed, so a reader (or a resumed run) never sees half a file
// and a failed write leaves the previous PATH as it was. On any failure PATH.tmp is removed and
// OutputFileError names PATH and the system's reason ("No space left on device", "File too
// large", "Permission denied", ...).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace crawler::core {

class OutputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void writeFileAtomic(const std::string& path, std::string_view bytes);

// The same write for a file made piece by piece (a GIF, frame after frame): PATH.tmp is created
// (and PATH recorded in the output folder's manifest) at construction, write() appends, commit()
// closes and renames it over PATH. Destroyed without commit(), PATH.tmp is removed and PATH left
// as it was. Every failure is an OutputFileError naming PATH and the system's reason.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(std::string_view bytes);
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  int fd_ = -1;
};

}  // namespace crawler::core
