// Nothing lost, nothing endless: the `crawler` program against what a user does by mistake or
// meets by bad luck, run as a real process. Each test checks the exit code, the one stderr line
// and what is left on disk. The README's "Exit codes, output folders, budgets and faults"
// section states the policies tested here:
//  - the budget is a hard cap, refused up front when it cannot hold the first generation;
//  - output folders: a non-empty folder is refused unless it is this command's own (--resume)
//    or --force removes what crawler wrote there (its manifest's list) and nothing else, never a
//    command's own input; a folder in use by another command is refused at once (its lock);
//  - options.toml repeats its run from any folder (absolute paths, no --resume);
//  - faults: a faulted episode is worth 0; a run where most episodes fault stops with exit 2;
//  - gait files name their robot; I/O errors give the system's reason, exit 1, no .tmp left;
//  - Ctrl-C saves the run and says how to resume it (exit 130).
// Numeric flags (NaN, infinities, negatives), special files (devices, FIFOs, folders) and
// corrupt policy files are in cli_exit_test.cpp; broken URDFs in cli_bad_input_test.cpp.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_crawler.hpp"

namespace crawler::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A folder of this process (ctest runs tests in parallel processes), removed at exit.
const fs::path kWork =
    fs::path(CRAWLER_BINARY_DIR) / "cli_robustness_test" / std::to_string(::getpid());
const std::string kSource = CRAWLER_SOURCE_DIR;
const std::string kUrdf = kSource + "/robots/crawler.urdf";
const std::string kGait = kSource + "/assets/gaits/crawler.gait";

class RemoveWork : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(kWork); }
};
const auto* const kRemoveWork = ::testing::AddGlobalTestEnvironment(new RemoveWork);

fs::path fresh(const std::string& name) {
  const fs::path d = kWork / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

std::vector<std::string> files(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

bool anyTmp(const fs::path& dir) {
  for (const std::string& f : files(dir))
    if (f.size() > 4 && f.compare(f.size() - 4, 4, ".tmp") == 0) return true;
  return false;
}

// The last data row's first field of a curve.csv: the env steps of the last record.
std::uint64_t lastRecordSteps(const fs::path& curve) {
  std::istringstream in(slurp(curve));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return std::stoull(last.substr(0, last.find(',')));
}

std::vector<std::string> toyTrain(const fs::path& out, const std::string& steps) {
  return {"train", "--toy", "--steps",    steps,    "--eval-every",
          "300",   "--out", out.string(), "--quiet"};
}

// ---- 2. the budget is a budget ----

TEST(Budget, ABudgetBelowTheFirstGenerationIsRefusedBeforeAnyWork) {
  const fs::path out = fresh("budget_small");
  const Outcome r = runCrawler(toyTrain(out, "100"));
  EXPECT_TRUE(r.oneLineError(2,
                             "--steps 100 does not cover the first generation (30 x 20 = 600 "
                             "env steps)"))
      << r.code << " " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a refused run left a folder";
}

TEST(Budget, HugeEpisodesOrPopulationsAreRefusedAtOnceNotRunForMillionsOfSteps) {
  const fs::path out = fresh("budget_huge");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--episode-steps", "100000"},
        std::vector<std::string>{"--population", "100000"}}) {
    Invocation run;
    run.args = {"train", "--urdf", kUrdf, "--steps", "3000", "--out", out.string(), "--quiet"};
    run.args.insert(run.args.end(), extra.begin(), extra.end());
    run.guard_seconds = 30.0;  // the refusal is immediate; running would take hours
    const Outcome r = runCrawler(run);
    EXPECT_FALSE(r.hung) << extra[0];
    EXPECT_TRUE(r.oneLineError(2, "does not fit") || r.oneLineError(2, "does not cover"))
        << extra[0] << ": " << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(Budget, ARunStopsAtTheLastGenerationThatFitsAndNeverPassesTheBudget) {
  // GA-IS: 600 steps of initial population, then 40 per generation: 1010 holds 600 + 10 x 40
  const fs::path out = fresh("budget_cap");
  const Outcome r = runCrawler({"train", "--toy", "--steps", "1010", "--out", out.string()});
  ASSERT_TRUE(r.exited && r.code == 0) << r.err;
  EXPECT_NE(r.out.find("done: 1000 env steps"), std::string::npos) << r.out;
  EXPECT_EQ(lastRecordSteps(out / "curve.csv"), 1000u);
  EXPECT_EQ(json::parse(slurp(out / "policy.json"))["env_steps"], 1000u);
  // SGA: 20-step episodes; 1010 holds 50 of them
  const fs::path sga = fresh("budget_cap_sga");
  const Outcome s = runCrawler(
      {"train", "--toy", "--method", "sga", "--steps", "1010", "--out", sga.string(), "--quiet"});
  ASSERT_TRUE(s.exited && s.code == 0) << s.err;
  EXPECT_EQ(lastRecordSteps(sga / "curve.csv"), 1000u);
}

TEST(Budget, AnExperimentWhoseMethodCannotStartIsRefused) {
  const fs::path out = fresh("budget_experiment");
  const Outcome r = runCrawler(
      {"experiment", "--preset", "quick", "--steps", "500", "--out", out.string(), "--quiet"});
  EXPECT_TRUE(r.oneLineError(2,
                             "the first generation (30 x 20 = 600 env steps) does not fit in "
                             "the budget of 500 steps"))
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// ---- 3. output folders ----

TEST(OutputFolder, ATrainingFolderIsNeverOverwrittenByAnotherCommand) {
  const fs::path run = fresh("folder_train");
  ASSERT_EQ(runCrawler(toyTrain(run, "600")).code, 0);
  const std::string options = slurp(run / "options.toml");
  const std::vector<std::string> before = files(run);
  const Outcome again = runCrawler(toyTrain(run, "600"));
  EXPECT_TRUE(again.oneLineError(2, "holds the output of `crawler train`): pass --resume"))
      << again.err;
  const Outcome eval = runCrawler({"eval", "--policy", (run / "policy.json").string(), "--episodes",
                                   "1", "--out", run.string()});
  EXPECT_TRUE(eval.oneLineError(2, run.string() + ": the folder is not empty")) << eval.err;
  const Outcome render = runCrawler({"render", "--urdf", kUrdf, "--out", run.string()});
  EXPECT_TRUE(render.oneLineError(2, "pass --force to replace it")) << render.err;
  const Outcome resume = runCrawler({"render", "--urdf", kUrdf, "--out", run.string(), "--resume"});
  EXPECT_EQ(resume.code, 2) << "render has no --resume";
  EXPECT_EQ(files(run), before);
  EXPECT_EQ(slurp(run / "options.toml"), options) << "the record for repeating the run changed";
}

TEST(OutputFolder, ForceReplacesCrawlerOutputSoNoOldFileSurvives) {
  const fs::path frames = fresh("folder_render");
  auto render = [&](const std::string& n, bool force) {
    std::vector<std::string> a{"render",   "--urdf", kUrdf,           "--gait", kGait,
                               "--frames", n,        "--width",       "64",     "--height",
                               "48",       "--out",  frames.string(), "--quiet"};
    if (force) a.push_back("--force");
    return runCrawler(a);
  };
  ASSERT_EQ(render("10", false).code, 0);
  EXPECT_TRUE(fs::exists(frames / "frame_0009.png"));
  EXPECT_TRUE(render("4", false).oneLineError(2, "pass --force"));
  EXPECT_TRUE(fs::exists(frames / "frame_0009.png")) << "a refused render touched the folder";
  ASSERT_EQ(render("4", true).code, 0);
  EXPECT_TRUE(fs::exists(frames / "frame_0003.png"));
  EXPECT_FALSE(fs::exists(frames / "frame_0004.png")) << "an old frame sits beside the new ones";
  EXPECT_EQ(json::parse(slurp(frames / "render.json"))["frames"], 4);
}

TEST(OutputFolder, AFolderOfTheUsersIsNeverClearedEvenWithForce) {
  const fs::path mine = fresh("folder_mine");
  writeFile(mine / "thesis.tex", "precious");
  const Outcome r = runCrawler({"render", "--urdf", kUrdf, "--out", mine.string(), "--force"});
  EXPECT_TRUE(r.oneLineError(2, "holds no crawler output (no .crawler-manifest)")) << r.err;
  EXPECT_EQ(slurp(mine / "thesis.tex"), "precious");
  EXPECT_EQ(files(mine), std::vector<std::string>{"thesis.tex"});
  // a file where the folder should be
  const Outcome f = runCrawler(toyTrain(mine / "thesis.tex", "600"));
  EXPECT_TRUE(f.oneLineError(2, "exists and is not a folder")) << f.err;
  // --resume into another command's folder, and into nothing
  const fs::path ev = fresh("folder_eval");
  const fs::path run = fresh("folder_for_eval");
  ASSERT_EQ(runCrawler(toyTrain(run, "600")).code, 0);
  ASSERT_EQ(runCrawler({"eval", "--policy", (run / "policy.json").string(), "--episodes", "1",
                        "--out", ev.string(), "--quiet"})
                .code,
            0);
  const Outcome into_eval =
      runCrawler({"train", "--toy", "--steps", "600", "--out", ev.string(), "--resume", "--quiet"});
  EXPECT_TRUE(into_eval.oneLineError(2, "holds the output of `crawler eval`, not of train"))
      << into_eval.err;
  const Outcome nothing = runCrawler(
      {"train", "--toy", "--steps", "600", "--out", (kWork / "no_run").string(), "--resume"});
  EXPECT_TRUE(nothing.oneLineError(2, "nothing to resume")) << nothing.err;
  EXPECT_FALSE(fs::exists(kWork / "no_run"));
}

// Issue 21: a policy trained with robot flags replays with them, and a flag that contradicts
// them is refused naming both values.
TEST(RobotSpec, ATouchLinkTrainedWithIsReplayedByEvalAndRender) {
  const fs::path run = fresh("spec_touch");
  const Outcome t = runCrawler({"train", "--urdf", kUrdf, "--touch-link", "forearm", "--steps",
                                "600", "--eval-every", "600", "--out", run.string(), "--quiet"});
  ASSERT_EQ(t.code, 0) << t.err;
  const json pj = json::parse(slurp(run / "policy.json"));
  EXPECT_EQ(pj["observation_size"], 4) << "the crawler's tip sensor and the forearm's";
  EXPECT_EQ(pj["robot"]["touch_links"], json::array({"forearm"}));
  // replayed without the flag: the policy's S = 4 only fits the robot with the forearm sensor
  const Outcome e = runCrawler(
      {"eval", "--policy", (run / "policy.json").string(), "--episodes", "2", "--quiet"});
  EXPECT_EQ(e.code, 0) << e.err;
  const Outcome r = runCrawler({"render", "--policy", (run / "policy.json").string(), "--frames",
                                "3", "--width", "64", "--height", "48", "--out",
                                (kWork / "spec_touch_frames").string(), "--quiet"});
  EXPECT_EQ(r.code, 0) << r.err;
  const Outcome other = runCrawler({"eval", "--policy", (run / "policy.json").string(),
                                    "--touch-link", "upper_arm", "--episodes", "1"});
  EXPECT_TRUE(other.oneLineError(2,
                                 "trained with touch links [forearm], the command gives "
                                 "--touch-link [upper_arm]"))
      << other.err;
  const Outcome base = runCrawler(
      {"eval", "--policy", (run / "policy.json").string(), "--fixed-base", "--episodes", "1"});
  EXPECT_TRUE(base.oneLineError(2,
                                "trained with the base from the URDF, the command gives "
                                "--fixed-base"))
      << base.err;
}

// Issue 21: the env a policy was trained in (here at 120 Hz) is the env eval and render replay,
// and a resume with another setting is refused naming both values.
TEST(RobotSpec, AnEnvSettingTrainedWithIsReplayedAndResumedExactly) {
  const fs::path run = fresh("spec_hz");
  std::vector<std::string> train{"train", "--urdf", kUrdf, "--physics-hz", "120", "--steps",
                                 "600", "--eval-every", "600", "--out", run.string(), "--quiet"};
  ASSERT_EQ(runCrawler(train).code, 0);
  const json pj = json::parse(slurp(run / "policy.json"));
  EXPECT_EQ(pj["env_config"]["physics_hz"], 120.0);
  const Outcome e = runCrawler({"eval", "--policy", (run / "policy.json").string(), "--episodes",
                                "1"});
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find(", 120 Hz,"), std::string::npos) << e.out;
  EXPECT_NE(slurp(run / "options.toml").find("\nphysics-hz = 120\n"), std::string::npos);
  std::vector<std::string> other = train;
  other[4] = "240";
  other[6] = "1200";
  other.push_back("--resume");
  EXPECT_TRUE(runCrawler(other).oneLineError(2, "trained with --physics-hz 120.0, not 240.0"))
      << runCrawler(other).err;
}

// Issue 23, finding 1: an options.toml of the user's made --force clear the whole folder.
TEST(OutputFolder, ForceRemovesOnlyWhatCrawlerWroteAndNeverTheCommandsInput) {
  const fs::path proj = fresh("folder_proj");
  writeFile(proj / "options.toml", "[train]\nsteps = 600\n");
  writeFile(proj / "thesis.txt", "x");
  fs::copy_file(kUrdf, proj / "robot.urdf");
  const Outcome r = runCrawler({"train", "--urdf", (proj / "robot.urdf").string(), "--steps", "600",
                                "--out", proj.string(), "--force", "--quiet"});
  EXPECT_TRUE(r.oneLineError(2,
                             "without a .crawler-manifest): --force removes only files a "
                             "manifest lists"))
      << r.err;
  EXPECT_EQ(files(proj), (std::vector<std::string>{"options.toml", "robot.urdf", "thesis.txt"}));

  // a run folder with a user's file added later: --force removes the run's files, not the note
  const fs::path run = fresh("folder_run_note");
  ASSERT_EQ(runCrawler(toyTrain(run, "600")).code, 0);
  writeFile(run / "notes.txt", "mine");
  std::vector<std::string> again = toyTrain(run, "900");
  again.push_back("--force");
  const Outcome replaced = runCrawler(again);
  ASSERT_EQ(replaced.code, 0) << replaced.err;
  EXPECT_EQ(slurp(run / "notes.txt"), "mine");
  EXPECT_GT(lastRecordSteps(run / "curve.csv"), 600u) << "the old run's curve survived";

  // eval and render reading a run cannot clear it
  const Outcome eval = runCrawler({"eval", "--policy", (run / "policy.json").string(), "--episodes",
                                   "1", "--out", run.string(), "--force"});
  EXPECT_TRUE(
      eval.oneLineError(2, "--force would clear the folder that holds this command's input " +
                               (run / "policy.json").string() + " (--policy)"))
      << eval.err;
  fs::copy_file(kGait, run / "mine.gait");
  const Outcome render =
      runCrawler({"render", "--urdf", kUrdf, "--gait", (run / "mine.gait").string(), "--out",
                  run.string(), "--force"});
  EXPECT_TRUE(render.oneLineError(2, "mine.gait (--gait)")) << render.err;
  EXPECT_TRUE(fs::exists(run / "policy.json"));
  EXPECT_TRUE(fs::exists(run / "checkpoint.bin"));
  // what the manifest says: this command, every file it wrote, and that it ended
  const std::string manifest = slurp(run / ".crawler-manifest");
  EXPECT_EQ(manifest.rfind("crawler output manifest 1\ncommand train\n", 0), 0u) << manifest;
  for (const char* f : {"options.toml", "policy.json", "curve.csv", "checkpoint.bin"})
    EXPECT_NE(manifest.find(std::string("\nwrote ") + f + "\n"), std::string::npos) << f;
  EXPECT_EQ(manifest.find("notes.txt"), std::string::npos);
  EXPECT_EQ(manifest.substr(manifest.size() - 9), "complete\n");
}

// Issue 23, finding 5: two commands on one folder mixed their files.
TEST(OutputFolder, AFolderInUseByAnotherCommandIsRefusedAtOnce) {
  const fs::path run = fresh("folder_locked");
  ASSERT_EQ(runCrawler(toyTrain(run, "600")).code, 0);
  const std::vector<std::string> before = files(run);
  // another crawler command holds the folder: its lock on the manifest
  const int fd = ::open((run / ".crawler-manifest").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  std::vector<std::string> force = toyTrain(run, "900");
  force.push_back("--force");
  const Outcome r = runCrawler(force);
  EXPECT_TRUE(r.oneLineError(2, run.string() + ": in use by another crawler command")) << r.err;
  std::vector<std::string> resume = toyTrain(run, "900");
  resume.push_back("--resume");
  EXPECT_TRUE(runCrawler(resume).oneLineError(2, "in use by another crawler command"));
  EXPECT_EQ(files(run), before);
  ::close(fd);
  EXPECT_EQ(runCrawler(force).code, 0) << "the lock ends with its holder";
}

// Issue 23, finding 9: a killed render's folder (frames, its marker not yet written) was refused.
TEST(OutputFolder, AKilledRendersFolderIsClearedByForce) {
  const fs::path frames = fresh("folder_killed_render");
  Invocation slow;
  slow.args = {"render",  "--urdf", kUrdf,      "--gait", kGait,   "--frames",      "4000",
               "--width", "64",     "--height", "48",     "--out", frames.string(), "--quiet"};
  slow.guard_seconds = 4.0;  // SIGKILLed mid-render (4000 frames take far longer)
  const Outcome killed = runCrawler(slow);
  ASSERT_TRUE(killed.hung) << "the render ended before it was killed: " << killed.err;
  const std::string manifest = slurp(frames / ".crawler-manifest");
  EXPECT_EQ(manifest.rfind("crawler output manifest 1\ncommand render\n", 0), 0u);
  EXPECT_EQ(manifest.find("complete"), std::string::npos);
  const Outcome again =
      runCrawler({"render", "--urdf", kUrdf, "--gait", kGait, "--frames", "3", "--width", "64",
                  "--height", "48", "--out", frames.string(), "--force", "--quiet"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_FALSE(fs::exists(frames / "frame_0003.png")) << "a killed run's frame survived --force";
  EXPECT_FALSE(anyTmp(frames));
}

TEST(OutputFolder, AnExperimentReRunWithFewerTrialsLeavesNoOldTrialBehind) {
  const fs::path out = fresh("folder_experiment");
  auto experiment = [&](const std::string& trials, bool force) {
    std::vector<std::string> a{"experiment", "--preset", "quick",     "--trials", trials,
                               "--steps",    "300",      "--methods", "sga",      "--jobs",
                               "1",          "--out",    out.string()};
    if (force) a.push_back("--force");
    return runCrawler(a);
  };
  const Outcome first = experiment("2", false);
  ASSERT_TRUE(first.exited && first.code == 0) << first.err;
  EXPECT_NE(first.out.find(": 2 runs on 1 job in "), std::string::npos) << first.out;
  EXPECT_TRUE(fs::exists(out / "sga" / "trial_1"));
  const Outcome refused = experiment("1", false);
  EXPECT_TRUE(refused.oneLineError(
      2,
      "holds the output of `crawler experiment`): pass --resume to continue that run, pass "
      "--force"))
      << refused.err;
  EXPECT_TRUE(fs::exists(out / "sga" / "trial_1"));
  const Outcome replaced = experiment("1", true);
  ASSERT_TRUE(replaced.exited && replaced.code == 0) << replaced.err;
  EXPECT_TRUE(fs::exists(out / "sga" / "trial_0"));
  EXPECT_FALSE(fs::exists(out / "sga" / "trial_1")) << "an old trial beside the new summary";
}

TEST(OutputFolder, AnExperimentResumedReusesItsRunsAndWritesTheSameSummary) {
  const fs::path out = fresh("resume_experiment");
  auto experiment = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> a{"experiment", "--preset", "quick",     "--trials", "2",
                               "--steps",    "300",      "--methods", "sga",      "--jobs",
                               "1",          "--out",    out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return runCrawler(a);
  };
  const Outcome first = experiment({});
  ASSERT_TRUE(first.exited && first.code == 0) << first.err;
  const std::string summary = slurp(out / "summary.json"), curves = slurp(out / "curves.csv");
  // a trial folder is a training run's: `crawler eval` takes its policy.json
  const Outcome eval = runCrawler(
      {"eval", "--policy", (out / "sga" / "trial_0" / "policy.json").string(), "--episodes", "2"});
  EXPECT_TRUE(eval.exited && eval.code == 0) << eval.err;
  EXPECT_NE(eval.out.find("episode value"), std::string::npos) << eval.out;
  fs::remove(out / "sga" / "trial_1" / "checkpoint.bin");  // as if killed before its first record
  fs::remove(out / "summary.json");
  const Outcome resumed = experiment({"--resume"});
  ASSERT_TRUE(resumed.exited && resumed.code == 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resume: 1 of 2 runs already in"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("trial_1/checkpoint.bin: missing (the run had not reached its first "
                             "record): running it again"),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(slurp(out / "summary.json"), summary);
  EXPECT_EQ(slurp(out / "curves.csv"), curves);
  const Outcome both = experiment({"--resume", "--force"});
  EXPECT_TRUE(both.oneLineError(2, "--resume and --force exclude each other")) << both.err;
  const Outcome other = runCrawler({"experiment", "--preset", "quick", "--trials", "3", "--steps",
                                    "300", "--methods", "sga", "--out", out.string(), "--resume"});
  EXPECT_TRUE(other.oneLineError(2, "/trials: 2 there, 3 now")) << other.err;
  const Outcome none = runCrawler(
      {"experiment", "--preset", "quick", "--out", (kWork / "no_experiment").string(), "--resume"});
  EXPECT_TRUE(none.oneLineError(2, "nothing to resume")) << none.err;
}

// Issue 23 finding 10: resuming an experiment killed before its config.json starts it from the
// beginning (it said "pass --resume", then "nothing to resume"), and a resume through
// --config DIR/config.json keeps the description, so summary.json is the bytes of one run.
TEST(OutputFolder, AnExperimentKilledBeforeItsConfigResumesFromTheStartAndConfigResumeKeepsTheBytes) {
  const fs::path out = fresh("resume_early");
  const std::vector<std::string> a{"experiment", "--preset", "quick", "--trials",  "1",
                                   "--steps",    "300",      "--methods", "sga", "--jobs",
                                   "1",          "--out",    out.string(), "--quiet"};
  ASSERT_EQ(runCrawler(a).code, 0);
  const std::string summary = slurp(out / "summary.json");
  // as if killed before config.json: only the manifest and options.toml were written
  for (const std::string& f : files(out))
    if (f != ".crawler-manifest" && f != "options.toml") fs::remove_all(out / f);
  std::vector<std::string> resume = a;
  resume.push_back("--resume");
  const Outcome r = runCrawler(resume);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(out / "summary.json"), summary);
  // the same experiment through its own config.json: the description it was started with stays
  const Outcome c = runCrawler({"experiment", "--config", (out / "config.json").string(),
                                "--trials", "1", "--steps", "300", "--methods", "sga", "--jobs",
                                "1", "--out", out.string(), "--resume", "--quiet"});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(slurp(out / "summary.json"), summary);
}

// Issue 23 finding 10: exit codes and messages as the README states them.
TEST(Messages, EmptyNamesUnrecordablePathsOptionsLinesAndUnwritableFolders) {
  const fs::path out = fresh("messages");
  // an output folder that cannot be created is an I/O failure: exit 1 (was 2)
  const Outcome ro = runCrawler(toyTrain("/sys/crawler-test-out", "600"));
  EXPECT_TRUE(ro.oneLineError(1, "/sys/crawler-test-out: cannot create the output folder: "))
      << ro.code << " " << ro.err;
  // an empty file name is refused, not taken as "none"
  EXPECT_TRUE(runCrawler({"--options", "", "train", "--toy", "--steps", "600", "--out", out.string()})
                  .oneLineError(2, "--options: an empty file name"));
  EXPECT_TRUE(runCrawler({"render", "--toy", "--gif", "", "--out", out.string()})
                  .oneLineError(2, "--gif: an empty file name"));
  // a path options.toml cannot write back is refused before any work
  const Outcome nl = runCrawler(toyTrain(kWork / "a\nb", "600"));
  EXPECT_TRUE(nl.oneLineError(2, "--out: a path with a line break or both quote kinds")) << nl.err;
  const Outcome q = runCrawler(toyTrain(kWork / "it's \"x\"", "600"));
  EXPECT_TRUE(q.oneLineError(2, "--out: a path with a line break or both quote kinds")) << q.err;
  EXPECT_FALSE(fs::exists(kWork / "a\nb"));
  // an options file's bad value is named with its line
  const fs::path f = kWork / "bad_line.toml";
  writeFile(f, "# comment\n[train]\ntoy = true\nsteps = 0x10\n");
  const Outcome o = runCrawler({"--options", f.string(), "train", "--out", out.string()});
  EXPECT_TRUE(o.oneLineError(2, f.string() + ": line 4: --steps: value must be a decimal number, "
                                             "not '0x10'"))
      << o.err;
  EXPECT_FALSE(fs::exists(out));
}

// Issue 23 finding 11: an implausible robot is named before training, one line per finding.
TEST(Messages, AnImplausibleRobotIsWarnedAboutNamingTheLink) {
  std::string u = slurp(kUrdf);
  const std::string tip = "<mass value=\"0.02\"/>";
  u.replace(u.find(tip), tip.size(), "<mass value=\"1e9\"/>");
  const fs::path urdf = kWork / "heavy_tip.urdf";
  writeFile(urdf, u);
  const fs::path run = fresh("heavy_tip");
  const Outcome r = runCrawler({"train", "--urdf", urdf.string(), "--steps", "600", "--eval-every",
                                "600", "--out", run.string()});
  EXPECT_NE(r.err.find("crawler: warning: " + urdf.string() + ": link 'tip': weighs 1e+09 kg, "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("joint 'shoulder': its effort 3 N m cannot hold the 1e+09 kg"),
            std::string::npos)
      << r.err;
}

// Issue 21 item 5: an experiment takes the robot options too (flags or its config's "robot"
// object), records them in config.json, and a run from that file repeats the experiment.
TEST(RobotSpec, AnExperimentsRobotOptionsAreRecordedAndRepeated) {
  const fs::path a = fresh("experiment_robot_a"), b = fresh("experiment_robot_b");
  const Outcome r = runCrawler({"experiment", "--preset", "quick", "--urdf", kUrdf, "--touch-link",
                                "forearm", "--threshold", "1", "--trials", "1", "--steps", "300",
                                "--methods", "sga", "--out", a.string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json cfg = json::parse(slurp(a / "config.json"));
  EXPECT_EQ(cfg["robot"]["touch_links"], json::array({"forearm"}));
  const json summary = json::parse(slurp(a / "summary.json"));
  EXPECT_EQ(summary["config"]["robot"], cfg["robot"]);
  const Outcome again = runCrawler(
      {"experiment", "--config", (a / "config.json").string(), "--out", b.string(), "--quiet"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(a / "curves.csv"), slurp(b / "curves.csv"));
  // a bad "robot" object is named
  const fs::path bad = kWork / "bad_robot.json";
  json c = cfg;
  c["robot"]["fixed_base"] = "yes";
  writeFile(bad, c.dump());
  const Outcome e = runCrawler({"experiment", "--config", bad.string(), "--out",
                                (kWork / "never").string()});
  EXPECT_TRUE(e.oneLineError(2, bad.string() + ": robot: \"fixed_base\" must be true, false or null"))
      << e.err;
}

TEST(Threads, TrainOnTwoThreadsWritesTheBytesOfOneThread) {
  auto train = [&](const std::string& threads) {
    const fs::path out = fresh("threads_" + threads);
    const Outcome r = runCrawler({"train", "--urdf", kUrdf, "--steps", "900", "--eval-every", "300",
                                  "--eval-episodes", "4", "--threads", threads, "--out",
                                  out.string(), "--quiet"});
    EXPECT_TRUE(r.exited && r.code == 0) << r.err;
    return out;
  };
  const fs::path one = train("1"), two = train("2");
  for (const char* f : {"curve.csv", "checkpoint.bin", "policy.json"})
    EXPECT_EQ(slurp(two / f), slurp(one / f)) << f;
  EXPECT_NE(slurp(two / "options.toml").find("\nthreads = 2\n"), std::string::npos);
}

// ---- 5. options.toml repeats its run, after --resume too, from any folder ----

TEST(OptionsFile, AfterResumesItRepeatsTheWholeRunFromAnotherFolder) {
  const fs::path work = fresh("repeat");
  fs::create_directories(work / "a");
  fs::copy_file(kUrdf, work / "a" / "robot.urdf");
  auto train = [&](const std::string& steps, bool resume) {
    Invocation run;
    run.cwd = work / "a";  // relative --urdf and --out
    run.args = {"train",        "--urdf", "robot.urdf", "--steps", steps,
                "--population", "10",     "--children", "4",       "--eval-every",
                "200",          "--out",  "run",        "--quiet"};
    if (resume) run.args.push_back("--resume");
    return runCrawler(run);
  };
  ASSERT_EQ(train("400", false).code, 0);
  ASSERT_EQ(train("800", true).code, 0);
  const Outcome shorter = train("600", true);
  EXPECT_TRUE(shorter.oneLineError(2, "--steps 600 is less than the 800 env steps")) << shorter.err;
  const fs::path run = work / "a" / "run";
  const std::string toml = slurp(run / "options.toml");
  EXPECT_NE(toml.find("\nsteps = 800\n"), std::string::npos) << toml;
  EXPECT_EQ(toml.find("\nresume"), std::string::npos) << toml;
  EXPECT_NE(toml.find("\nurdf = \"" + (work / "a" / "robot.urdf").string() + "\"\n"),
            std::string::npos)
      << toml;

  // from another folder: the same run, bit for bit, without --resume
  fs::create_directories(work / "b");
  Invocation again;
  again.cwd = work / "b";
  again.args = {"--options", (run / "options.toml").string(), "train", "--out", "copy"};
  const Outcome r = runCrawler(again);
  ASSERT_TRUE(r.exited && r.code == 0) << r.err;
  EXPECT_EQ(slurp(work / "b" / "copy" / "curve.csv"), slurp(run / "curve.csv"));
  EXPECT_EQ(slurp(work / "b" / "copy" / "checkpoint.bin"), slurp(run / "checkpoint.bin"));
  // and its policy evaluates from there (policy.json names the URDF by absolute path)
  Invocation eval;
  eval.cwd = work / "b";
  eval.args = {"eval", "--policy", (run / "policy.json").string(), "--episodes", "1"};
  const Outcome e = runCrawler(eval);
  EXPECT_TRUE(e.exited && e.code == 0) << e.err;
}

TEST(OptionsFile, AResumeWithOtherSettingsNamesThoseThatDiffer) {
  const fs::path run = fresh("resume_mismatch");
  ASSERT_EQ(runCrawler({"train", "--toy", "--steps", "600", "--population", "12", "--seed", "3",
                        "--out", run.string(), "--quiet"})
                .code,
            0);
  const Outcome r = runCrawler({"train", "--toy", "--steps", "1200", "--population", "13", "--seed",
                                "3", "--out", run.string(), "--resume", "--quiet"});
  EXPECT_TRUE(r.oneLineError(2, "(--population 12 in the checkpoint, 13 now)")) << r.err;
  EXPECT_EQ(r.err.find("seed"), std::string::npos) << "the seed matched: " << r.err;
}

TEST(OptionsFile, MistakesInTheFileAreNamedWithTheirLine) {
  const fs::path dir = fresh("bad_options");
  const std::pair<std::string, std::string> cases[] = {
      {"[train]\nurdf = \"robots/crawler.urdf\nsteps = 600\n",
       "line 2: the value of 'urdf' opens a string with \" that is not closed on its line"},
      {"[train]\nsteps = 600\n\n[train]\nseed = 2\n",
       "line 4: section [train] given twice (first at line 1)"},
      {"[train]\nsteps = 600\nsteps = 1200\n", "line 3: 'steps' given twice in [train]"},
      {"[train]\nresume = true\n", "line 2: 'resume' cannot be set in an options file"},
      {"[train]\nforce = true\n", "line 2: 'force' cannot be set in an options file"},
      {"[train]\nsteps = 600\npopulation = 3e1\n",
       "line 3: --population: value must be a whole number"}};
  int k = 0;
  for (const auto& [text, message] : cases) {
    const fs::path f = dir / ("case" + std::to_string(k++) + ".toml");
    writeFile(f, text);
    const Outcome r = runCrawler({"--options", f.string(), "train", "--toy", "--steps", "600",
                                  "--out", (dir / "never").string()});
    EXPECT_TRUE(r.oneLineError(2, f.string() + ": " + message)) << text << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "never"));
}

// ---- 6. exploding physics is reported ----

// robots/crawler.urdf with a 10 mg arm on 10 kN m servos: every episode runs away.
fs::path explodingUrdf() {
  std::string u = slurp(kUrdf);
  u = std::regex_replace(u, std::regex(R"re(<mass value="0\.(10|08|02)"/>)re"),
                         "<mass value=\"1e-5\"/>");
  u = std::regex_replace(
      u, std::regex(R"re(ixx="[^"]+" ixy="0" ixz="0" iyy="[^"]+" iyz="0" izz="[^"]+")re"),
      "ixx=\"1e-11\" ixy=\"0\" ixz=\"0\" iyy=\"1e-11\" iyz=\"0\" izz=\"1e-11\"");
  u = std::regex_replace(u, std::regex(R"re(effort="[0-9.]+")re"), "effort=\"1e4\"");
  u = std::regex_replace(u, std::regex(R"re(velocity="[0-9.]+")re"), "velocity=\"1e4\"");
  const fs::path p = kWork / "exploding.urdf";
  writeFile(p, u);
  return p;
}

TEST(Faults, TrainEvalAndGaitStopWithExitTwoWhenMostEpisodesFault) {
  const fs::path urdf = explodingUrdf();
  const fs::path run = fresh("faults_train");
  const Outcome t = runCrawler(
      {"train", "--urdf", urdf.string(), "--steps", "3000", "--out", run.string(), "--quiet"});
  EXPECT_TRUE(t.oneLineError(2, "the physics blew up in 30 of 30 training episodes")) << t.err;
  EXPECT_NE(t.err.find(urdf.string()), std::string::npos) << t.err;
  // what it had is saved, and the faults are counted in curve.csv
  ASSERT_TRUE(fs::exists(run / "policy.json"));
  const std::string curve = slurp(run / "curve.csv");
  EXPECT_NE(curve.find(",episodes,faulted_episodes,eval_faulted,fell_episodes,eval_fell\n"),
            std::string::npos)
      << curve;
  EXPECT_NE(curve.find(",0,0,10,0,0\n"), std::string::npos)
      << "10 of 10 evaluation episodes: " << curve;

  const fs::path ev = fresh("faults_eval");
  const Outcome e = runCrawler({"eval", "--policy", (run / "policy.json").string(), "--episodes",
                                "6", "--out", ev.string(), "--quiet"});
  EXPECT_TRUE(e.oneLineError(2, "the physics blew up in 6 of 6 episodes")) << e.err;
  const json j = json::parse(slurp(ev / "eval.json"));
  EXPECT_EQ(j["faulted_episodes"], 6);
  EXPECT_EQ(j["mean"], 0.0) << "a faulted episode is worth 0";
  EXPECT_EQ(j["max"], 0.0);

  const Outcome g = runCrawler({"gait", "--urdf", urdf.string(), "--gait", kGait, "--steps", "40"});
  EXPECT_TRUE(g.oneLineError(2, "the physics blew up at step 1 of 40")) << g.err;

  // issue 23 finding 7: an experiment applies the same rule (it reported "final 0.000" and exit 0)
  const fs::path ex = fresh("faults_experiment");
  const Outcome x = runCrawler({"experiment", "--preset", "quick", "--urdf", urdf.string(),
                                "--trials", "1", "--steps", "3000", "--methods", "sga",
                                "--threshold", "1", "--out", ex.string(), "--quiet"});
  EXPECT_TRUE(x.oneLineError(2, urdf.string() + ": the physics blew up in 10 of 10 training "
                                                "episodes of sga trial 0"))
      << x.code << " " << x.err;
  EXPECT_FALSE(fs::exists(ex / "summary.json")) << "no summary of a run that says nothing";
}

TEST(Faults, AnOrdinaryRunCountsNoFaults) {
  const fs::path run = fresh("faults_none");
  const Outcome t = runCrawler(
      {"train", "--urdf", kUrdf, "--steps", "600", "--eval-every", "600", "--out", run.string()});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(t.out.find(" fell "), std::string::npos) << "no fall count without the rule: " << t.out;
  const std::string curve = slurp(run / "curve.csv");
  EXPECT_NE(curve.find(",30,0,0,0,0\n"), std::string::npos) << curve;
}

// The fall rule's episodes are worth 0 and are no faults: curve.csv and eval.json count them on
// their own. max_tilt 0.3 degrees: nearly every policy of the crawler rocks its body past it.
TEST(Faults, FallsAreCountedApartFromFaultsInTheCurveAndInEval) {
  const fs::path run = fresh("falls_train");
  const Outcome t = runCrawler({"train", "--urdf", kUrdf, "--steps", "600", "--eval-every", "600",
                                "--max-tilt", "0.3", "--out", run.string()});
  ASSERT_EQ(t.code, 0) << t.err;
  // each record line says how many episodes fell, when the fall rule is on
  EXPECT_TRUE(std::regex_search(t.out, std::regex("\n?steps +[0-9]+  eval .*  fell [1-9][0-9]* "
                                                  "of [0-9]+ \\(eval [0-9]+\\)\n")))
      << t.out;
  std::istringstream lines(slurp(run / "curve.csv"));
  std::string header, row, last;
  std::getline(lines, header);
  while (std::getline(lines, row)) last = row;
  const auto cell = [&](const std::string& name) {
    std::vector<std::string> names, cells;
    std::string c;
    for (std::istringstream h(header); std::getline(h, c, ',');) names.push_back(c);
    for (std::istringstream v(last); std::getline(v, c, ',');) cells.push_back(c);
    const auto at = std::find(names.begin(), names.end(), name);
    EXPECT_NE(at, names.end()) << name << " in " << header;
    return at == names.end() ? -1 : std::stoll(cells.at(std::size_t(at - names.begin())));
  };
  // a fall ends its episode early: the 600 steps hold more than the first generation's 30
  EXPECT_GT(cell("episodes"), 30);
  EXPECT_EQ(cell("faulted_episodes"), 0);
  EXPECT_GT(cell("fell_episodes"), 0) << last;
  EXPECT_LE(cell("fell_episodes"), cell("episodes"));
  EXPECT_GT(cell("eval_fell"), 0) << last;
  EXPECT_LE(cell("eval_fell"), 10);
  EXPECT_EQ(cell("eval_faulted"), 0);

  const fs::path ev = fresh("falls_eval");
  ASSERT_EQ(runCrawler({"eval", "--policy", (run / "policy.json").string(), "--episodes", "6",
                        "--out", ev.string(), "--quiet"})
                .code,
            0);
  const json j = json::parse(slurp(ev / "eval.json"));
  EXPECT_EQ(j["faulted_episodes"], 0);
  EXPECT_GT(j["fell_episodes"].get<int>(), 0) << "eval replays the run's max_tilt";
  EXPECT_LE(j["fell_episodes"].get<int>(), 6);
}

// ---- 7. a gait file names its robot ----

TEST(GaitFile, AGaitForAnotherRobotOrForNoneIsRefused) {
  const std::string cylinder = kSource + "/assets/gaits/crawler_cylinder.gait";
  const Outcome r = runCrawler({"gait", "--urdf", kUrdf, "--gait", cylinder});
  EXPECT_TRUE(r.oneLineError(
      2, cylinder + ": a gait for robot 'crawler_cylinder', but " + kUrdf + " is robot 'crawler'"))
      << r.err;
  EXPECT_TRUE(r.out.empty()) << "no distance printed: " << r.out;
  const fs::path headless = kWork / "headless.gait";
  writeFile(headless, "0 0\n1 0\n1 1\n0 1\n");
  const Outcome n = runCrawler({"gait", "--urdf", kUrdf, "--gait", headless.string()});
  EXPECT_TRUE(n.oneLineError(2, headless.string() + ": names no robot")) << n.err;
  const Outcome render = runCrawler(
      {"render", "--urdf", kUrdf, "--gait", cylinder, "--out", (kWork / "never").string()});
  EXPECT_TRUE(render.oneLineError(2, "a gait for robot 'crawler_cylinder'")) << render.err;
  EXPECT_FALSE(fs::exists(kWork / "never"));
  // the shipped gaits play on their own robots
  for (const char* robot : {"crawler", "crawler_cylinder", "crawler_twin"}) {
    const Outcome ok =
        runCrawler({"gait", "--urdf", kSource + "/robots/" + robot + ".urdf", "--gait",
                    kSource + "/assets/gaits/" + robot + ".gait", "--steps", "8"});
    EXPECT_TRUE(ok.exited && ok.code == 0) << robot << ": " << ok.err;
  }
}

// ---- 9. a full disk ----

TEST(FullDisk, AFailedWriteSaysWhyExitsOneAndLeavesNoTmpFile) {
  // 2 KiB per file: options.toml fits, the first checkpoint does not
  const fs::path run = fresh("full_train");
  Invocation t;
  t.args = toyTrain(run, "600");
  t.file_size_limit = 2048;
  const Outcome r = runCrawler(t);
  EXPECT_TRUE(r.oneLineError(1, "write failed: File too large")) << r.code << " " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(run.string()), std::string::npos) << "names the file: " << r.err;
  EXPECT_FALSE(anyTmp(run)) << "left behind: " << ::testing::PrintToString(files(run));

  const fs::path frames = fresh("full_render");
  Invocation f;
  f.args = {"render",   "--urdf", kUrdf,   "--gait",        kGait,
            "--frames", "3",      "--out", frames.string(), "--quiet"};
  f.file_size_limit = 4096;  // a 640 x 480 frame is larger
  const Outcome fr = runCrawler(f);
  EXPECT_TRUE(fr.oneLineError(1, "write failed: File too large")) << fr.code << " " << fr.err;
  EXPECT_FALSE(anyTmp(frames)) << "left behind: " << ::testing::PrintToString(files(frames));
}

// Issue 23 finding 6: gnuplot does not check its writes; a figure it could not write whole is an
// output lost (exit 1 naming it), not a truncated PNG and exit 0.
TEST(FullDisk, AnExperimentWhoseFigureCannotBeWrittenExitsOneAndLeavesNoPartialPng) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const fs::path out = fresh("full_experiment");
  Invocation x;
  x.args = {"experiment", "--preset", "quick",   "--threshold",  "1.0", "--trials", "1",
            "--steps",    "300",      "--methods", "sga", "--out", out.string(), "--quiet"};
  x.file_size_limit = 16384;  // the CSV and JSON files fit, figure5.png (about 35 kB) does not
  const Outcome r = runCrawler(x);
  EXPECT_TRUE(r.oneLineError(1, (out / "figure5.png").string() + ": gnuplot wrote an incomplete PNG"))
      << r.code << " " << r.err;
  EXPECT_TRUE(fs::exists(out / "curves.csv")) << "the data are written first";
  EXPECT_FALSE(fs::exists(out / "figure5.png"));
  EXPECT_FALSE(anyTmp(out)) << "left behind: " << ::testing::PrintToString(files(out));
}

// ---- 12. messages ----

TEST(Interrupt, CtrlCSavesTheRunAndSaysHowToResumeIt) {
  const fs::path run = fresh("interrupted");
  Invocation t;
  t.args = {"train", "--toy", "--steps", "2000000", "--eval-every", "300", "--out", run.string()};
  t.signal = SIGINT;
  t.signal_after = "steps      600";  // the first record after the initial population
  t.guard_seconds = 120.0;
  const Outcome r = runCrawler(t);
  ASSERT_FALSE(r.hung);
  EXPECT_TRUE(r.oneLineError(130, "interrupted at ")) << r.code << " " << r.err;
  EXPECT_NE(r.err.find("continue it with the same command and --resume"), std::string::npos)
      << r.err;
  ASSERT_TRUE(fs::exists(run / "checkpoint.bin"));
  const std::uint64_t saved = json::parse(slurp(run / "policy.json"))["env_steps"];
  EXPECT_NE(r.err.find("interrupted at " + std::to_string(saved) + " of 2000000 env steps"),
            std::string::npos)
      << "the message and the saved run agree: " << r.err;
  EXPECT_FALSE(anyTmp(run));
  // resumed to a smaller total, it finishes
  const Outcome resumed =
      runCrawler({"train", "--toy", "--steps", std::to_string(saved + 400), "--eval-every", "300",
                  "--out", run.string(), "--resume", "--quiet"});
  EXPECT_TRUE(resumed.exited && resumed.code == 0) << resumed.err;
}

TEST(Help, FlagsReadPlainly) {
  const Outcome r = runCrawler({"render", "--help"});
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--no-labels "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("{false}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace crawler::testing
