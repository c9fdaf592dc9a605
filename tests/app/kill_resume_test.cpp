// A real kill: `crawler train` runs in a child process and is killed with SIGKILL at a random
// (seeded) moment after its first checkpoint appeared; `crawler train ... --resume` then runs to
// completion. Checked, at 4 kill moments per configuration (the toy env and robots/crawler.urdf):
//  (a) the resumed run's curve.csv, policy.json and checkpoint.bin equal those of an
//      uninterrupted run with the same flags, byte for byte;
//  (b) the kill lost at most the work since the last checkpoint: the checkpoint is at least as
//      recent as the last record the killed run reported, it was taken at a record (its records
//      are a prefix of the uninterrupted run's), and the resumed run reports exactly the records
//      after it (nothing before it is redone, nothing after it is skipped);
//  (c) no half-written file: every file present right after the kill parses (the checkpoint
//      loads, curve.csv is whole lines and a prefix of the uninterrupted curve, policy.json is
//      valid JSON, options.toml is whole), a *.tmp left by the kill does not survive into the
//      completed run, and the completed run folder holds exactly checkpoint.bin, curve.csv,
//      policy.json and options.toml.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crawler/learn/checkpoint.hpp"
#include "crawler/learn/curve.hpp"
#include "crawler/learn/learner.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const fs::path kWork = fs::path(CRAWLER_BINARY_DIR) / "kill_resume_test";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

// The env steps of every progress line ("steps N  eval ...") in a run's stdout, whole lines only.
std::vector<std::uint64_t> reportedSteps(const std::string& out) {
  std::vector<std::uint64_t> steps;
  const std::size_t end = out.rfind('\n');
  if (end == std::string::npos) return steps;
  for (const std::string& l : lines(out.substr(0, end + 1))) {
    unsigned long long n = 0;
    if (std::sscanf(l.c_str(), "steps %llu", &n) == 1) steps.push_back(n);
  }
  return steps;
}

// A running `crawler` child: stdin /dev/null, stdout and stderr to files.
struct Child {
  pid_t pid = -1;
  fs::path out, err;
};

Child spawn(const std::vector<std::string>& args, const std::string& tag) {
  fs::create_directories(kWork);
  Child c;
  c.out = kWork / ("out_" + tag);
  c.err = kWork / ("err_" + tag);
  std::vector<std::string> argv_s{CRAWLER_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  c.pid = ::fork();
  if (c.pid == 0) {
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(127);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return c;
}

// Polls until the child ends (returns its wait status) or `until()` holds (returns -1; the
// child keeps running). A hang guard kills it after `guard_seconds`.
template <class Until>
int waitFor(const Child& c, Until until, double guard_seconds = 300.0) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(guard_seconds);
  while (true) {
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) return status;
    if (until()) return -1;
    if (Clock::now() > deadline) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      ADD_FAILURE() << "crawler still running after " << guard_seconds << " s (killed)";
      return status;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

int waitExit(const Child& c) {
  return waitFor(c, [] { return false; });
}

bool exitedZero(int status) {
  return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// What a finished run folder holds: the three results and options.toml (the effective
// options, which name the folder and --resume, so it is not compared between runs).
const std::set<std::string> kRunFiles{".crawler-manifest", "checkpoint.bin", "curve.csv",
                                      "options.toml", "policy.json"};

bool isTmp(const std::string& n) {
  return n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0;
}

struct Reference {
  std::string curve, policy, checkpoint;
  std::vector<std::string> curve_lines;
  double seconds_after_first_checkpoint = 0.0;
};

class KillResume : public ::testing::Test {
 protected:
  // Uninterrupted run in kWork/NAME_ref, timed from its first checkpoint to its exit.
  Reference reference(const std::string& name, const std::vector<std::string>& flags) {
    const fs::path dir = kWork / (name + "_ref");
    fs::remove_all(dir);
    std::vector<std::string> args = flags;
    args.insert(args.end(), {"--out", dir.string()});
    const Child c = spawn(args, name + "_ref");
    int status = waitFor(c, [&] { return fs::exists(dir / "checkpoint.bin"); });
    const auto first = Clock::now();
    if (status == -1) status = waitExit(c);
    Reference r;
    r.seconds_after_first_checkpoint = std::chrono::duration<double>(Clock::now() - first).count();
    EXPECT_TRUE(exitedZero(status)) << slurp(c.err);
    r.curve = slurp(dir / "curve.csv");
    r.policy = slurp(dir / "policy.json");
    r.checkpoint = slurp(dir / "checkpoint.bin");
    r.curve_lines = lines(r.curve);
    EXPECT_GE(r.curve_lines.size(), 4u) << "too few records for kills in between";
    EXPECT_EQ(names(dir), kRunFiles);
    return r;
  }

  // `kills` times: runs `flags` in kWork/NAME_killK, kills it at a seeded random moment after
  // its first checkpoint, checks the folder, resumes it and compares with the reference.
  // `canonical_checkpoint`: whether equal states give equal checkpoint bytes (not for CMA-ES,
  // whose pagmo archive holds a buffer it allocates uninitialised and never reads; its records
  // and policy are still compared byte for byte).
  void killAndResume(const std::string& name, const std::vector<std::string>& flags,
                     std::uint64_t rng_seed, int kills, bool canonical_checkpoint = true) {
    const Reference ref = reference(name, flags);
    if (HasFailure()) return;
    std::mt19937_64 rng(rng_seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < kills; ++k) {
      // the first kill right at the first checkpoint (it may land in the first curve/policy
      // write), the others at random moments of the run's remaining time, one in each of
      // kills-1 equal slices of its first 90 %
      double delay =
          k == 0 ? 0.0
                 : 0.9 * (k - 1 + unit(rng)) / (kills - 1) * ref.seconds_after_first_checkpoint;
      const std::string tag = name + "_kill" + std::to_string(k);
      SCOPED_TRACE(tag);
      const fs::path dir = kWork / tag;
      std::vector<std::string> args = flags;
      args.insert(args.end(), {"--out", dir.string()});

      // the machine is shared: should the run finish before the kill, try again sooner
      bool killed = false;
      Child c;
      for (int attempt = 0; attempt < 6 && !killed; ++attempt, delay /= 3) {
        fs::remove_all(dir);
        c = spawn(args, tag);
        int status = waitFor(c, [&] { return fs::exists(dir / "checkpoint.bin"); });
        ASSERT_EQ(status, -1) << "the run ended before its first checkpoint: " << slurp(c.err);
        const auto at = Clock::now() + std::chrono::duration<double>(delay);
        status = waitFor(c, [&] { return Clock::now() >= at; });
        if (status == -1) {
          ::kill(c.pid, SIGKILL);
          ::waitpid(c.pid, &status, 0);
        }
        killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
        if (!killed) {
          ASSERT_TRUE(exitedZero(status)) << slurp(c.err);
        }
      }
      ASSERT_TRUE(killed) << "never killed before the run completed";

      // (c) every file present right after the kill parses
      const std::set<std::string> after_kill = names(dir);
      for (const std::string& n : after_kill)
        EXPECT_TRUE(kRunFiles.count(isTmp(n) ? n.substr(0, n.size() - 4) : n))
            << "unexpected file " << n;
      if (after_kill.count("options.toml")) {
        const std::string text = slurp(dir / "options.toml");
        EXPECT_TRUE(!text.empty() && text.back() == '\n' &&
                    text.find("\n[train]\n") != std::string::npos &&
                    text.find("\nsteps = ") != std::string::npos)
            << "options.toml after the kill is incomplete:\n"
            << text;
      }
      std::unique_ptr<crawler::learn::Learner> ckpt;
      try {
        ckpt = crawler::learn::Learner::load((dir / "checkpoint.bin").string());
      } catch (const std::exception& e) {
        FAIL() << "checkpoint after the kill does not load: " << e.what();
      }
      const auto& records = ckpt->records();
      ASSERT_FALSE(records.empty());
      ASSERT_LT(records.size(), ref.curve_lines.size())
          << "checkpoint has more records than the run";
      // the checkpoint was taken at a record, and its records are the uninterrupted run's
      EXPECT_EQ(ckpt->envSteps(), records.back().env_steps);
      for (std::size_t i = 0; i < records.size(); ++i)
        EXPECT_EQ(crawler::learn::curveCsvRow(records[i]), ref.curve_lines[i + 1])
            << "record " << i;
      if (after_kill.count("curve.csv")) {
        const std::string text = slurp(dir / "curve.csv");
        ASSERT_FALSE(text.empty());
        EXPECT_EQ(text.back(), '\n') << "curve.csv ends in a partial line";
        const std::vector<std::string> l = lines(text);
        // written after the checkpoint: the same records, or one fewer when killed in between
        EXPECT_TRUE(l.size() == records.size() + 1 || l.size() == records.size())
            << l.size() - 1 << " curve rows, checkpoint has " << records.size() << " records";
        for (std::size_t i = 0; i < l.size() && i < ref.curve_lines.size(); ++i)
          EXPECT_EQ(l[i], ref.curve_lines[i]) << "curve.csv line " << i;
      }
      if (after_kill.count("policy.json")) {
        nlohmann::json j;
        try {
          j = nlohmann::json::parse(slurp(dir / "policy.json"));
        } catch (const std::exception& e) {
          ADD_FAILURE() << "policy.json after the kill is not valid JSON: " << e.what();
        }
        EXPECT_EQ(j.value("format", std::string()), "crawler-policy-1");
        const auto steps = j.value("env_steps", std::uint64_t(0));
        EXPECT_TRUE(steps == records.back().env_steps ||
                    (records.size() >= 2 && steps == records[records.size() - 2].env_steps))
            << "policy.json at " << steps << " steps, checkpoint at " << records.back().env_steps;
      }
      std::string tmp_files;
      for (const std::string& n : after_kill)
        if (isTmp(n)) tmp_files += " " + n;
      std::printf(
          "%s: killed %.3f s after the first checkpoint; checkpoint at %llu env steps "
          "(%zu of %zu records); left:%s\n",
          tag.c_str(), delay, static_cast<unsigned long long>(ckpt->envSteps()), records.size(),
          ref.curve_lines.size() - 1, tmp_files.empty() ? " no .tmp" : tmp_files.c_str());
      // (b) nothing the killed run reported is newer than its checkpoint (a kill right at the
      // first checkpoint may come before the first progress line)
      const std::vector<std::uint64_t> reported = reportedSteps(slurp(c.out));
      if (!reported.empty()) {
        EXPECT_GE(ckpt->envSteps(), reported.back())
            << "the kill lost work already checkpointed and reported";
      }

      // resume to completion
      std::vector<std::string> resume_args = args;
      resume_args.push_back("--resume");
      const Child r = spawn(resume_args, tag + "_resume");
      ASSERT_TRUE(exitedZero(waitExit(r))) << slurp(r.err);
      // (b) the resumed run reports exactly the records after the checkpoint
      std::vector<std::uint64_t> expected_steps;
      for (std::size_t i = records.size() + 1; i < ref.curve_lines.size(); ++i)
        expected_steps.push_back(std::stoull(ref.curve_lines[i]));
      EXPECT_EQ(reportedSteps(slurp(r.out)), expected_steps);
      // (a) byte for byte the uninterrupted run
      EXPECT_EQ(slurp(dir / "curve.csv"), ref.curve);
      EXPECT_EQ(slurp(dir / "policy.json"), ref.policy);
      if (canonical_checkpoint) {
        EXPECT_TRUE(slurp(dir / "checkpoint.bin") == ref.checkpoint) << "checkpoint.bin differs";
      }
      // (c) no temporary file survives into the completed run
      EXPECT_EQ(names(dir), kRunFiles);
      if (!HasFailure()) fs::remove_all(dir);
      for (const Child* x : std::initializer_list<const Child*>{&c, &r}) {
        fs::remove(x->out);
        fs::remove(x->err);
      }
    }
  }
};

TEST_F(KillResume, ToyRunKilledAtFourMomentsResumesExactly) {
  killAndResume("toy", {"train", "--toy", "--steps", "30000", "--eval-every", "500", "--seed", "6"},
                /*rng_seed=*/6001, /*kills=*/4);
}

TEST_F(KillResume, CrawlerUrdfRunKilledAtFourMomentsResumesExactly) {
  killAndResume("urdf",
                {"train", "--urdf", std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf",
                 "--steps", "2000", "--eval-every", "250", "--seed", "6"},
                /*rng_seed=*/6002, /*kills=*/4);
}

// The stock peers resume exactly too (pagmo's state is in the checkpoint).
TEST_F(KillResume, CmaesAndXnesRunsKilledResumeExactly) {
  for (const std::string method : {"cmaes", "xnes"})
    killAndResume("urdf_" + method,
                  {"train", "--urdf", std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf",
                   "--method", method, "--steps", "2000", "--eval-every", "250", "--seed", "6"},
                  /*rng_seed=*/6003, /*kills=*/2, /*canonical_checkpoint=*/method != "cmaes");
}

}  // namespace
