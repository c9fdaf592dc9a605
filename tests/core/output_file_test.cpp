// Tests of lib/crawler/core/output_file.hpp: the one atomic write of the program. The bytes arrive
// whole or not at all; a failed write names the file and the system's reason, keeps the old
// file, and leaves no PATH.tmp.
#include "crawler/core/output_file.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace crawler::core {
namespace {

namespace fs = std::filesystem;

const fs::path kDir =
    fs::path(CRAWLER_BINARY_DIR) / ("output_file_test_" + std::to_string(::getpid()));

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(OutputFile, WritesAndReplacesWholeFiles) {
  fs::create_directories(kDir);
  const fs::path p = kDir / "a.bin";
  const std::string big(3u << 20, 'x');  // several write() calls' worth
  writeFileAtomic(p.string(), big);
  EXPECT_EQ(slurp(p), big);
  std::string binary("a\0b\n", 4);
  writeFileAtomic(p.string(), binary);
  EXPECT_EQ(slurp(p), binary);
  writeFileAtomic(p.string(), "");
  EXPECT_EQ(fs::file_size(p), 0u);
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  fs::remove_all(kDir);
}

TEST(OutputFile, AMissingFolderIsNamedWithTheReason) {
  const std::string p = "/nonexistent_folder_for_crawler_test/x.txt";
  try {
    writeFileAtomic(p, "data");
    FAIL() << "no error";
  } catch (const OutputFileError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(p + ": cannot create ", 0), 0u) << m;
    EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
  }
}

// A full disk, made by a file-size limit in a child process: write() fails with EFBIG.
TEST(OutputFile, AFailedWriteKeepsTheOldFileAndLeavesNoTmp) {
  fs::create_directories(kDir);
  const fs::path p = kDir / "kept.txt";
  writeFileAtomic(p.string(), "old contents");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{1024, 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    try {
      writeFileAtomic(p.string(), std::string(10000, 'n'));
    } catch (const OutputFileError& e) {
      const std::string m = e.what();
      ::_exit(m == p.string() + ": write failed: File too large" ? 0 : 2);
    }
    ::_exit(3);  // no error
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "2: wrong message, 3: no error";
  EXPECT_EQ(slurp(p), "old contents");
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  fs::remove_all(kDir);
}

TEST(AtomicFile, APieceByPieceFileAppearsWholeAtCommitOnly) {
  fs::create_directories(kDir);
  const fs::path p = kDir / "pieces.bin";
  writeFileAtomic(p.string(), "old");
  {
    AtomicFile f(p.string());
    f.write("abc");
    f.write(std::string(2u << 20, 'y'));
    EXPECT_EQ(slurp(p), "old") << "PATH is untouched until commit()";
    EXPECT_TRUE(fs::exists(p.string() + ".tmp"));
    f.commit();
    EXPECT_THROW(f.write("late"), OutputFileError);
    EXPECT_THROW(f.commit(), OutputFileError);
  }
  EXPECT_EQ(slurp(p), "abc" + std::string(2u << 20, 'y'));
  {
    AtomicFile abandoned(p.string());
    abandoned.write("never seen");
  }  // destroyed without commit: the .tmp goes, PATH stays
  EXPECT_EQ(fs::file_size(p), 3u + (2u << 20));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
  EXPECT_THROW(AtomicFile("/nonexistent_folder_for_crawler_test/x.gif"), OutputFileError);
  fs::remove_all(kDir);
}

}  // namespace
}  // namespace crawler::core
