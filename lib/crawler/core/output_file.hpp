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

}  // namespace crawler::core
