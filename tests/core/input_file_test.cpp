// Tests of lib/crawler/core/input_file.hpp: regular files only, a size cap, and a clear problem for
// everything else (a folder, a device that never ends, a FIFO that would block, a missing file).
#include "crawler/core/input_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace crawler::core {
namespace {

namespace fs = std::filesystem;

std::string problem(const std::string& path, std::uintmax_t cap = 1u << 20) {
  try {
    readInputFile(path, cap);
  } catch (const InputFileError& e) {
    return e.what();
  }
  return "";
}

const fs::path kDir = fs::path(CRAWLER_BINARY_DIR) / ("input_file_test_" + std::to_string(::getpid()));

TEST(InputFile, ReadsARegularFileWhole) {
  fs::create_directories(kDir);
  const fs::path f = kDir / "a.txt";
  std::string text(100000, 'x');
  text += "\nend";
  std::ofstream(f, std::ios::binary) << text;
  EXPECT_EQ(readInputFile(f.string(), 1u << 20), text);
  EXPECT_EQ(problem(f.string(), 1000), "too large (100004 bytes, limit 1000)");
  fs::remove_all(kDir);
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
  fs::create_directories(kDir);
  EXPECT_EQ(problem(kDir.string()), "is a folder, not a file");
  EXPECT_EQ(problem("/dev/zero"), "is not a regular file (a FIFO, a device or a socket)");
  const fs::path fifo = kDir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(problem(fifo.string()), "is not a regular file (a FIFO, a device or a socket)");
  EXPECT_EQ(problem((kDir / "missing").string()), "cannot open: No such file or directory");
  fs::remove_all(kDir);
}

}  // namespace
}  // namespace crawler::core
