#include "crawler/core/output_manifest.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <system_error>

#include "crawler/core/output_file.hpp"

namespace crawler::core {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeader = "crawler output manifest 1";

std::mutex g_mutex;
OutputFolderClaim* g_active = nullptr;

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      out += s[i + 1] == 'n' ? '\n' : s[i + 1];
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

// The manifest's text -> its entries; nothing when it is empty (a creator killed before the
// header: nothing was written yet). Throws ManifestError naming `file`.
std::optional<ManifestInfo> parse(const std::string& text, const std::string& file) {
  if (text.empty()) return ManifestInfo{};
  ManifestInfo info;
  std::size_t at = 0, line_no = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();  // a last line cut by a kill
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    if (line_no == 1) {
      if (line != kHeader)
        throw ManifestError(file + ": not a crawler output manifest (line 1 is not '" + kHeader +
                            "')");
      continue;
    }
    info.complete = false;
    if (line.rfind("command ", 0) == 0) {
      info.command = line.substr(8);
    } else if (line.rfind("wrote ", 0) == 0) {
      const std::string rel = unescape(line.substr(6));
      if (std::find(info.wrote.begin(), info.wrote.end(), rel) == info.wrote.end())
        info.wrote.push_back(rel);
    } else if (line == "complete") {
      info.complete = true;
    } else if (!line.empty()) {
      throw ManifestError(file + ":" + std::to_string(line_no) + ": not a manifest entry: '" +
                          line.substr(0, 60) + "'");
    }
  }
  return info;
}

std::string readFd(int fd) {
  std::string text;
  char buf[65536];
  ::lseek(fd, 0, SEEK_SET);
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

// An entry that stays inside the folder: relative, no '..', not the manifest itself.
bool inside(const fs::path& rel) {
  if (rel.empty() || rel.is_absolute()) return false;
  for (const auto& part : rel)
    if (part == "..") return false;
  return rel != kManifestName;
}

}  // namespace

std::optional<ManifestInfo> readManifest(const fs::path& dir) {
  const fs::path file = dir / kManifestName;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    throw OutputFileError(file.string() + ": cannot read: " + std::strerror(errno));
  }
  const std::string text = readFd(fd);
  ::close(fd);
  return parse(text, file.string());
}

OutputFolderClaim::OutputFolderClaim(fs::path dir, int fd) : dir_(std::move(dir)), fd_(fd) {}

OutputFolderClaim::~OutputFolderClaim() {
  std::lock_guard<std::mutex> hold(g_mutex);
  if (g_active == this) g_active = nullptr;
  ::close(fd_);  // releases the lock
}

std::unique_ptr<OutputFolderClaim> OutputFolderClaim::lock(const fs::path& dir_in) {
  const fs::path dir = fs::absolute(dir_in).lexically_normal();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw OutputFileError(dir_in.string() + ": cannot create the output folder: " + ec.message());
  const fs::path file = dir / kManifestName;
  const std::string shown = (dir_in / kManifestName).string();
  for (int attempt = 0; attempt < 8; ++attempt) {
    int fd = ::open(file.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT) {
      // create it locked under another name, then link it into place: nobody sees it unlocked
      const fs::path tmp =
          dir / (std::string(kManifestName) + "." + std::to_string(::getpid()) + ".tmp");
      fd = ::open(tmp.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0) throw OutputFileError(shown + ": cannot create: " + std::strerror(errno));
      ::flock(fd, LOCK_EX | LOCK_NB);
      const int linked = ::link(tmp.c_str(), file.c_str());
      const int err = errno;
      ::unlink(tmp.c_str());
      if (linked == 0) {
        std::unique_ptr<OutputFolderClaim> claim(new OutputFolderClaim(dir, fd));
        return claim;
      }
      ::close(fd);
      if (err == EEXIST) continue;  // another command created it first: try to lock that one
      throw OutputFileError(shown + ": cannot create: " + std::strerror(err));
    }
    if (fd < 0) throw OutputFileError(shown + ": cannot open: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw ManifestError(dir_in.string() +
                            ": in use by another crawler command (it holds the lock on " + shown +
                            "); wait for it to end or choose another --out");
      throw OutputFileError(shown + ": cannot lock: " + std::strerror(err));
    }
    // the file may have been replaced between open and flock: lock the one that is in place
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) != 0 || ::stat(file.c_str(), &b) != 0 || a.st_ino != b.st_ino) {
      ::close(fd);
      continue;
    }
    std::unique_ptr<OutputFolderClaim> claim(new OutputFolderClaim(dir, fd));
    claim->previous_ = parse(readFd(fd), shown);  // on a throw, the claim's destructor unlocks
    return claim;
  }
  throw ManifestError(shown + ": cannot lock: it keeps being replaced by another process");
}

std::vector<std::string> OutputFolderClaim::removePrevious() {
  std::vector<std::string> failed;
  if (!previous_) return failed;
  std::vector<fs::path> folders;
  std::error_code ec;
  for (const std::string& entry : previous_->wrote) {
    const fs::path rel(entry);
    if (!inside(rel)) continue;
    for (const fs::path& p : {dir_ / rel, fs::path((dir_ / rel).string() + ".tmp")}) {
      const fs::file_status st = fs::symlink_status(p, ec);
      if (!fs::exists(st)) continue;
      if (fs::is_directory(st)) {
        folders.push_back(p);
        continue;
      }
      if (!fs::remove(p, ec) && ec) failed.push_back(p.string() + ": " + ec.message());
    }
  }
  // emptied folders, deepest first; one that still holds something not crawler's stays
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) {
    return a.string().size() > b.string().size();
  });
  for (const fs::path& f : folders) {
    if (fs::is_empty(f, ec)) fs::remove(f, ec);
  }
  return failed;
}

void OutputFolderClaim::append(const std::string& line) {
  const std::string text = line + "\n";
  ::lseek(fd_, 0, SEEK_END);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw OutputFileError((dir_ / kManifestName).string() +
                            ": write failed: " + std::strerror(n < 0 ? errno : EIO));
    done += static_cast<std::size_t>(n);
  }
}

void OutputFolderClaim::start(const std::string& command, bool resume) {
  std::lock_guard<std::mutex> hold(g_mutex);
  noted_.clear();
  const bool keep = resume && previous_ && !previous_->command.empty();
  if (keep) {
    noted_ = previous_->wrote;
    std::sort(noted_.begin(), noted_.end());
  } else {
    if (::ftruncate(fd_, 0) != 0)
      throw OutputFileError((dir_ / kManifestName).string() +
                            ": cannot rewrite: " + std::strerror(errno));
    append(kHeader);
    append("command " + command);
  }
  g_active = this;
}

void OutputFolderClaim::complete() {
  std::lock_guard<std::mutex> hold(g_mutex);
  append("complete");
}

void noteOutput(const fs::path& path) {
  std::lock_guard<std::mutex> hold(g_mutex);
  if (!g_active) return;
  const fs::path rel = fs::absolute(path).lexically_normal().lexically_relative(g_active->dir_);
  if (!inside(rel)) return;
  fs::path prefix;
  for (const auto& part : rel) {
    prefix /= part;
    const std::string s = prefix.string();
    auto at = std::lower_bound(g_active->noted_.begin(), g_active->noted_.end(), s);
    if (at != g_active->noted_.end() && *at == s) continue;
    g_active->append("wrote " + escape(s));
    g_active->noted_.insert(at, s);
  }
}

}  // namespace crawler::core
