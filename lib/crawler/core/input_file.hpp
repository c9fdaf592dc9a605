// Reading a file a user names (URDF, gait, policy, experiment config, options file): regular
// files only, with a size cap. A folder, a FIFO, a device or a socket is refused before it is
// opened, so `/dev/zero` cannot fill memory and a FIFO cannot block; a file over the cap is
// refused before it is read.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace crawler::core {

// The problem alone, without the path ("is a folder, not a file", "cannot open: No such file or
// directory", ...): each caller prefixes it the way its errors read.
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputFileError unless `path` is a regular file of at most `max_bytes`; opens nothing.
// Returns its size.
std::uintmax_t checkInputFile(const std::string& path, std::uintmax_t max_bytes);
// The whole content of `path` after checkInputFile. Throws InputFileError.
std::string readInputFile(const std::string& path, std::uintmax_t max_bytes);

}  // namespace crawler::core
