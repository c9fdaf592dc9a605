#include "crawler/core/output_file.hpp"

#include "crawler/core/output_manifest.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace crawler::core {

namespace {

[[noreturn]] void fail(const std::string& path, const char* what, int err, const std::string& tmp) {
  std::remove(tmp.c_str());
  throw OutputFileError(path + ": " + what + ": " + std::strerror(err));
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  noteOutput(path_);  // recorded in the folder's manifest before it exists (its .tmp too)
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    throw OutputFileError(path_ + ": cannot create " + tmp_ + ": " + std::strerror(err));
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ < 0) return;
  ::close(fd_);
  std::remove(tmp_.c_str());
}

void AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) throw OutputFileError(path_ + ": written after it was committed or failed");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd_);
      fd_ = -1;
      fail(path_, "write failed", err, tmp_);
    }
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw OutputFileError(path_ + ": committed twice or after a failure");
  const int fd = fd_;
  fd_ = -1;
  // close() reports what a network or quota file system only finds out at the end.
  if (::close(fd) != 0) fail(path_, "write failed", errno, tmp_);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    fail(path_, "cannot rename the temporary file into place", errno, tmp_);
}

void writeFileAtomic(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

}  // namespace crawler::core
