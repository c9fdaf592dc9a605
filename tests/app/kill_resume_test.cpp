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
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "crawler/learn/checkpoint.hpp"
#include "crawler/learn/curve.hpp"
#include "crawler/learn/learner.hpp"
#include "run_crawler.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const fs::path kWork = fs::path(CRAWLER_BINARY_DIR) / "kill_resume_test";

using crawler::testing::Child;
using crawler::testing::Outcome;
using crawler::testing::slurp;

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

// `crawler ARGS` as a child process (run_crawler.hpp: stdin /dev/null, stdout and stderr
// captured, a hang guard of 300 s).
crawler::testing::Invocation crawlerRun(const std::vector<std::string>& args) {
  fs::create_directories(kWork);
  crawler::testing::Invocation run;
  run.args = args;
  return run;
}

// Until the child ends: how it ended; a failure when the hang guard had to kill it.
const Outcome& finish(Child& c) {
  const Outcome& o = c.wait();
  if (o.hung) ADD_FAILURE() << "crawler still running after its guard time (killed)";
  return o;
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
    Child c(crawlerRun(args));
    c.runUntil([&] { return fs::exists(dir / "checkpoint.bin"); });
    const auto first = Clock::now();
    const Outcome& o = finish(c);
    Reference r;
    r.seconds_after_first_checkpoint = std::chrono::duration<double>(Clock::now() - first).count();
    EXPECT_TRUE(o.ok()) << o.err;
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
      std::optional<Child> c;
      for (int attempt = 0; attempt < 6 && !killed; ++attempt, delay /= 3) {
        fs::remove_all(dir);
        c.emplace(crawlerRun(args));
        ASSERT_TRUE(c->runUntil([&] { return fs::exists(dir / "checkpoint.bin"); }))
            << "the run ended before its first checkpoint: " << c->err();
        const auto at = Clock::now() + std::chrono::duration<double>(delay);
        if (c->runUntil([&] { return Clock::now() >= at; })) c->kill(SIGKILL);
        const Outcome& o = finish(*c);
        killed = o.killedBy(SIGKILL);
        if (!killed) {
          ASSERT_TRUE(o.ok()) << o.err;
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
      const std::vector<std::uint64_t> reported = reportedSteps(c->out());
      if (!reported.empty()) {
        EXPECT_GE(ckpt->envSteps(), reported.back())
            << "the kill lost work already checkpointed and reported";
      }

      // resume to completion
      std::vector<std::string> resume_args = args;
      resume_args.push_back("--resume");
      Child r(crawlerRun(resume_args));
      const Outcome& resumed = finish(r);
      ASSERT_TRUE(resumed.ok()) << resumed.err;
      // (b) the resumed run reports exactly the records after the checkpoint
      std::vector<std::uint64_t> expected_steps;
      for (std::size_t i = records.size() + 1; i < ref.curve_lines.size(); ++i)
        expected_steps.push_back(std::stoull(ref.curve_lines[i]));
      EXPECT_EQ(reportedSteps(resumed.out), expected_steps);
      // (a) byte for byte the uninterrupted run
      EXPECT_EQ(slurp(dir / "curve.csv"), ref.curve);
      EXPECT_EQ(slurp(dir / "policy.json"), ref.policy);
      if (canonical_checkpoint) {
        EXPECT_TRUE(slurp(dir / "checkpoint.bin") == ref.checkpoint) << "checkpoint.bin differs";
      }
      // (c) no temporary file survives into the completed run
      EXPECT_EQ(names(dir), kRunFiles);
      if (!HasFailure()) fs::remove_all(dir);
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
