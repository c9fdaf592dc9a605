#include "crawler/core/output_file.hpp"

#include "crawler/core/output_manifest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace crawler::core {

namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int err, const std::string& tmp) {
  std::remove(tmp.c_str());
  throw OutputFileError(path + ": " + what + ": " + std::strerror(err));
}

}  // namespace

void writeFileAtomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  noteOutput(path);  // recorded in the folder's manifest before it exists (its .tmp too)
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw OutputFileError(path + ": cannot create " + tmp + ": " + std::strerror(err));
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      fail(path, "write failed", err, tmp);
    }
    done += static_cast<std::size_t>(n);
  }
  // close() reports what a network or quota file system only finds out at the end.
  if (::close(fd) != 0) fail(path, "write failed", errno, tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    fail(path, "cannot rename the temporary file into place", errno, tmp);
}

}  // namespace crawler::core
