// Every broken URDF in tests/robot/bad/ (and a huge one made here) given to the real `crawler`
// program: `inspect` and `train` exit 2 with exactly one line on stderr that names the file,
// never die by a signal and never hang (each run is killed after a generous guard time).
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_crawler.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kBad = std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/bad/";
const fs::path kWork = fs::path(CRAWLER_BINARY_DIR) / "cli_bad_input_test";

using crawler::testing::Outcome;

// Runs CRAWLER_EXE with `args`, stdin from /dev/null, CRAWLER_PACKAGE_PATH removed from its
// environment; kills it after `guard_seconds` (a hang guard, not a timing check).
Outcome crawler(const std::vector<std::string>& args, double guard_seconds = 120.0) {
  fs::create_directories(kWork);
  crawler::testing::Invocation run;
  run.args = args;
  run.guard_seconds = guard_seconds;
  run.unset_env = {"CRAWLER_PACKAGE_PATH"};
  return crawler::testing::runCrawler(run);
}

struct BadFile {
  std::string file, fragment;
};

// Readable in test listings (ctest names) instead of gtest's byte dump.
void PrintTo(const BadFile& b, std::ostream* os) {
  *os << b.file;
}

std::vector<BadFile> badFiles() {
  std::vector<BadFile> out;
  std::ifstream in(kBad + "expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab != std::string::npos) out.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return out;
}

// The contract for bad input: exit code 2, exactly one line on stderr naming the file.
void expectOneLineError(const Outcome& r, const std::string& path, const std::string& fragment) {
  EXPECT_FALSE(r.hung) << path << ": still running after the guard time";
  ASSERT_TRUE(r.exited) << path << ": ended by signal " << r.signal << " (" << strsignal(r.signal)
                        << "); stderr: " << r.err;
  EXPECT_EQ(r.code, 2) << path << "; stderr: " << r.err;
  ASSERT_FALSE(r.err.empty()) << path;
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

class CliBadFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(CliBadFile, InspectExitsTwoWithOneLine) {
  const std::string path = kBad + GetParam().file;
  expectOneLineError(crawler({"inspect", path}), path, GetParam().fragment);
}

TEST_P(CliBadFile, TrainExitsTwoWithOneLineAndLeavesNoRunFolder) {
  const std::string path = kBad + GetParam().file;
  const fs::path out = kWork / ("run_" + GetParam().file);
  fs::remove_all(out);
  expectOneLineError(
      crawler({"train", "--urdf", path, "--out", out.string(), "--steps", "600", "--quiet"}), path,
      GetParam().fragment);
  EXPECT_FALSE(fs::exists(out)) << "a failed start left " << out;
}

INSTANTIATE_TEST_SUITE_P(Files, CliBadFile, ::testing::ValuesIn(badFiles()),
                         [](const ::testing::TestParamInfo<BadFile>& p) {
                           std::string n = p.param.file.substr(0, p.param.file.find('.'));
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(Cli, HugeFileIsRefusedByInspectAndTrain) {
  fs::create_directories(kWork);
  const std::string path = (kWork / "huge.urdf").string();
  {
    std::ofstream f(path);
    f << "<robot name=\"huge\">";
    const std::string link = "<link name=\"l\"/>";
    for (std::size_t n = 0; n < (17u << 20) / link.size(); ++n) f << link;
    f << "</robot>";
  }
  expectOneLineError(crawler({"inspect", path}), path, "file: too large");
  expectOneLineError(crawler({"train", "--urdf", path, "--out", (kWork / "run_huge").string(),
                              "--steps", "600", "--quiet"}),
                     path, "file: too large");
  fs::remove(path);
}

TEST(Cli, MissingFileAndFolderAreOneLineErrors) {
  expectOneLineError(crawler({"inspect", "/nonexistent/robot.urdf"}), "/nonexistent/robot.urdf",
                     "cannot open");
  expectOneLineError(crawler({"inspect", kBad}), kBad, "file: ");
}

TEST(Cli, EveryShippedRobotInspectsCleanly) {
  for (const auto& e : fs::directory_iterator(std::string(CRAWLER_SOURCE_DIR) + "/robots")) {
    if (e.path().extension() != ".urdf") continue;
    const Outcome r = crawler({"inspect", e.path().string()});
    EXPECT_TRUE(r.exited && r.code == 0) << e.path() << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_NE(r.out.find("policy class sigmoid-gaussian        parameters "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("policy class periodic-gaussian       parameters "), std::string::npos) << r.out;
  }
  // the default crawler: (2S+1) J = 14 and (6+T) J + 1 = 15
  const Outcome c = crawler({"inspect", std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"});
  EXPECT_NE(c.out.find("policy class sigmoid-gaussian        parameters 14\n"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("policy class periodic-gaussian       parameters 15\n"), std::string::npos) << c.out;
}

}  // namespace

namespace {

// The runner's environment reaches the program: a package:// mesh is found through
// CRAWLER_PACKAGE_PATH set for the child, and not found when the child's environment drops the
// variable although this process has it.
TEST(Cli, PackagePathComesFromTheEnvironment) {
  const std::string urdf = kBad + "missing_package_mesh.urdf";
  const fs::path pkg = kWork / "packages";
  fs::create_directories(pkg / "no_such_package" / "meshes");
  fs::copy_file(std::string(CRAWLER_SOURCE_DIR) + "/robots/meshes/upper_arm.stl",
                pkg / "no_such_package" / "meshes" / "arm.stl",
                fs::copy_options::overwrite_existing);
  crawler::testing::Invocation found;
  found.args = {"inspect", urdf};
  found.set_env = {{"CRAWLER_PACKAGE_PATH", pkg.string()}};
  const Outcome r = crawler::testing::runCrawler(found);
  EXPECT_TRUE(r.ok()) << r.err;
  EXPECT_NE(r.out.find("mesh triangles "), std::string::npos) << r.out;

  const char* before = std::getenv("CRAWLER_PACKAGE_PATH");
  const std::string saved = before ? before : "";
  ::setenv("CRAWLER_PACKAGE_PATH", pkg.c_str(), 1);
  const Outcome dropped = crawler({"inspect", urdf});  // unset_env CRAWLER_PACKAGE_PATH
  if (before)
    ::setenv("CRAWLER_PACKAGE_PATH", saved.c_str(), 1);
  else
    ::unsetenv("CRAWLER_PACKAGE_PATH");
  expectOneLineError(dropped, urdf, "not found: no package search paths");
  fs::remove_all(pkg);
}

}  // namespace
