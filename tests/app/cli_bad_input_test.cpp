// Every broken URDF in tests/robot/bad/ (and a huge one made here) given to the real `crawler`
// program: `inspect` and `train` exit 2 with exactly one line on stderr that names the file,
// never die by a signal and never hang (each run is killed after a generous guard time).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

const std::string kBad = std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/bad/";
const fs::path kWork = fs::path(CRAWLER_BINARY_DIR) / "cli_bad_input_test";

struct Outcome {
  bool exited = false;  // ended by exit(), not by a signal
  int code = -1;        // exit code when exited
  int signal = 0;       // the signal that ended it, when not exited
  bool hung = false;    // killed after the guard time
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs CRAWLER_EXE with `args`, stdin from /dev/null, CRAWLER_PACKAGE_PATH removed from its
// environment; kills it after `guard_seconds` (a hang guard, not a timing check).
Outcome crawler(const std::vector<std::string>& args, double guard_seconds = 120.0) {
  fs::create_directories(kWork);
  static int counter = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const fs::path out = kWork / ("out_" + tag), err = kWork / ("err_" + tag);
  std::vector<std::string> argv_s{CRAWLER_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "CRAWLER_PACKAGE_PATH=", 21) != 0) env_s.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(127);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  Outcome r;
  if (pid < 0) return r;
  int status = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(guard_seconds);
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      r.hung = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.exited = WIFEXITED(status);
  r.code = r.exited ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.out = slurp(out);
  r.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return r;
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
    EXPECT_NE(r.out.find("policy class sigmoid-gaussian   parameters "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("policy class periodic-gaussian  parameters "), std::string::npos) << r.out;
  }
  // the default crawler: (2S+1) J = 14 and (6+T) J + 1 = 15
  const Outcome c = crawler({"inspect", std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"});
  EXPECT_NE(c.out.find("policy class sigmoid-gaussian   parameters 14\n"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("policy class periodic-gaussian  parameters 15\n"), std::string::npos) << c.out;
}

}  // namespace
