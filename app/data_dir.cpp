// Where the program finds its robots and assets: beside the installed program
// (BINDIR/CRAWLER_DATA_FROM_BIN, i.e. PREFIX/share/crawler), else the source tree it was built
// from. A relative path the user gives that does not exist from the current folder is looked up
// there, so `crawler train --urdf robots/crawler.urdf` works from any folder.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "commands.hpp"

#ifndef CRAWLER_DATA_FROM_BIN
#define CRAWLER_DATA_FROM_BIN "../share/crawler"
#endif
#ifndef CRAWLER_SOURCE_DATA_DIR
#define CRAWLER_SOURCE_DATA_DIR "."
#endif

namespace crawler::app {

namespace fs = std::filesystem;

const fs::path& dataDir() {
  static const fs::path dir = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path installed = exe.parent_path() / CRAWLER_DATA_FROM_BIN;
      if (fs::is_directory(installed / "robots", ec))
        return fs::weakly_canonical(installed, ec);
    }
    return fs::path(CRAWLER_SOURCE_DATA_DIR);
  }();
  return dir;
}

std::string dataPath(const std::string& path) {
  std::error_code ec;
  if (path.empty() || fs::exists(path, ec)) return path;
  const fs::path p(path);
  if (p.is_relative()) {
    const fs::path shipped = dataDir() / p;
    if (fs::exists(shipped, ec)) return shipped.string();
  }
  return path;
}

CLI::Validator dataFile() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        text = dataPath(text);
        return {};
      },
      "");
}

}  // namespace crawler::app
