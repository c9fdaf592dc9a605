// The `crawler` program as a user meets it, run as a real process: exit codes (0 ok, 2 bad
// input or usage, one line on stderr), `crawler eval`, the options file (--options FILE.toml)
// and the options.toml every run folder gets (fed back, it repeats the run), and the training
// progress line (in place with '\r' on a terminal, absent when stdout is a pipe).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_crawler.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A folder of this process (ctest runs the tests in parallel processes, and output folders must
// start empty: the output-folder policy refuses to mix runs), removed at exit.
const fs::path kWork =
    fs::path(CRAWLER_BINARY_DIR) / "cli_exit_test" / std::to_string(::getpid());
const std::string kUrdf = std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf";
const std::string kArm3 = std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler_arm3.urdf";

// exited, code, hung, out, err (err is empty on a terminal: it shares out)
using crawler::testing::Outcome;
using crawler::testing::slurp;
using crawler::testing::writeFile;

// CRAWLER_EXE with `args`; stdout and stderr are pipes, stdin /dev/null (run_crawler.hpp).
Outcome crawler(const std::vector<std::string>& args, double guard_seconds = 300.0,
                const fs::path& cwd = {}) {
  crawler::testing::Invocation run;
  run.args = args;
  run.guard_seconds = guard_seconds;
  run.cwd = cwd;
  return crawler::testing::runCrawler(run);
}

// The same on a pseudo-terminal (stdin, stdout and stderr), 160 columns wide.
Outcome crawlerOnTerminal(const std::vector<std::string>& args, double guard_seconds = 300.0) {
  crawler::testing::Invocation run;
  run.args = args;
  run.guard_seconds = guard_seconds;
  run.terminal = true;
  run.terminal_rows = 40;
  run.terminal_cols = 160;
  return crawler::testing::runCrawler(run);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string show(const std::vector<std::string>& args) {
  std::string s = "crawler";
  for (const auto& a : args) s += " " + a;
  return s;
}

// The contract for bad input and usage: exit 2, one line on stderr with `fragment` in it.
void expectOneLineError(const Outcome& r, const std::string& fragment, const std::string& what) {
  ASSERT_FALSE(r.hung) << what;
  ASSERT_TRUE(r.exited) << what;
  EXPECT_EQ(r.code, 2) << what << "\nstderr: " << r.err;
  ASSERT_FALSE(r.err.empty()) << what;
  EXPECT_EQ(r.err.rfind("crawler: error: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << what << ": not one line:\n" << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << what << ": no '" << fragment << "' in\n"
                                                     << r.err;
}

void expectOk(const Outcome& r, const std::string& what) {
  ASSERT_FALSE(r.hung) << what;
  ASSERT_TRUE(r.exited && r.code == 0) << what << " exit " << r.code << "\nstderr: " << r.err;
}

// One small training run shared by the tests below (robots/crawler.urdf, seed 7).
const fs::path kRunA = kWork / "run_a";

class RemoveWork : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(kWork); }
};
const auto* const kRemoveWork = ::testing::AddGlobalTestEnvironment(new RemoveWork);

const fs::path& trainedRun() {
  static const fs::path dir = [] {
    const fs::path d = kRunA;
    fs::remove_all(d);
    const std::vector<std::string> args{
        "train", "--urdf",     kUrdf, "--steps", "1000", "--eval-every", "500",      "--population",
        "12",    "--children", "4",   "--seed",  "7",    "--out",        d.string(), "--quiet"};
    const Outcome r = crawler(args);
    EXPECT_TRUE(r.exited && r.code == 0) << show(args) << "\n" << r.err;
    return d;
  }();
  return dir;
}

// ---- help and usage errors ----

TEST(Help, ProgramAndEverySubcommandHelpExitZero) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--help"},
                                             {"--version"},
                                             {"inspect", "--help"},
                                             {"gait", "--help"},
                                             {"train", "--help"},
                                             {"eval", "--help"},
                                             {"experiment", "--help"},
                                             {"render", "--help"},
                                             {"search", "--help"}}) {
    const Outcome r = crawler(args);
    expectOk(r, show(args));
    EXPECT_TRUE(r.err.empty()) << show(args) << ": " << r.err;
    EXPECT_FALSE(r.out.empty()) << show(args);
    if (args.size() == 2) {
      EXPECT_NE(r.out.find("Usage:"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("--options FILE.toml " + args[0]), std::string::npos)
          << show(args) << ": the help does not mention the options file:\n"
          << r.out;
    }
  }
}

struct UsageCase {
  std::string name;
  std::vector<std::string> args;
  std::string fragment;  // expected in the one stderr line
};

void PrintTo(const UsageCase& c, std::ostream* os) {
  *os << show(c.args);
}

class UsageError : public ::testing::TestWithParam<UsageCase> {};

TEST_P(UsageError, ExitsTwoWithOneLine) {
  expectOneLineError(crawler(GetParam().args), GetParam().fragment, show(GetParam().args));
}

INSTANTIATE_TEST_SUITE_P(
    Cli, UsageError,
    ::testing::Values(
        UsageCase{"steps_not_a_number",
                  {"train", "--steps", "abc", "--urdf", kUrdf, "--out", "unused"},
                  "--steps: value must be a decimal number, not 'abc'"},
        // one numeric check for every option: no wrap-around, no NaN, no infinity
        UsageCase{"negative_budget_does_not_wrap",
                  {"train", "--steps", "-1", "--toy", "--out", "unused"},
                  "--steps: value must be in [1, 1099511627776], not '-1'"},
        UsageCase{"negative_seed_does_not_wrap",
                  {"train", "--steps", "10", "--toy", "--seed", "-3", "--out", "unused"},
                  "--seed: value must be in [0, 18446744073709551615], not '-3'"},
        UsageCase{"render_fps_nan", {"render", "--urdf", kUrdf, "--out", "unused", "--fps", "nan"},
                  "--fps: value must be a decimal number, not 'nan'"},
        UsageCase{"sga_rate_nan",
                  {"train", "--steps", "10", "--toy", "--sga-rate", "nan", "--out", "unused"},
                  "--sga-rate: value must be a decimal number, not 'nan'"},
        UsageCase{"threshold_inf",
                  {"experiment", "--preset", "quick", "--threshold", "inf", "--out", "unused"},
                  "--threshold: value must be a decimal number, not 'inf'"},
        UsageCase{"search_budget_out_of_range", {"search", "--steps", "1e20", "--out", "unused"},
                  "--steps: value must be a whole number in [1, 1000000000] written without a fraction or "
                  "exponent, not '1e20'"},
        // issue 23: decimal only, exponents for reals only
        UsageCase{"hex_refused", {"render", "--urdf", kUrdf, "--out", "unused", "--fps", "0x10"},
                  "--fps: value must be a decimal number, not '0x10'"},
        UsageCase{"exponent_for_an_integer",
                  {"train", "--steps", "1e3", "--toy", "--out", "unused"},
                  "--steps: value must be a whole number in [1, 1099511627776] written without a "
                  "fraction or exponent, not '1e3'"},
        UsageCase{"setting_exponent_for_an_integer",
                  {"train", "--steps", "600", "--toy", "--population", "3e1", "--out", "unused"},
                  "--population: value must be a whole number in"},
        // issue 23 finding 8: search's budget is a cap; below one round it is refused at once
        // (--space policy is train --method cem: the learner's first iteration must fit)
        UsageCase{"search_budget_below_one_round",
                  {"search", "--space", "policy", "--steps", "1000", "--out", "unused"},
                  "--steps 1000 does not cover the first round (40 candidates x 5 episodes x 20 = "
                  "4000 env steps): give --steps >= 4000 or a smaller --population / --episodes / "
                  "--episode-steps"},
        UsageCase{"search_gait_budget_below_one_round",
                  {"search", "--space", "gait", "--steps", "500", "--out", "unused"},
                  "--steps 500 does not cover one round (40 candidates x 20 steps) and the final "
                  "re-valuation (6 x 20 steps) = 920 env steps"},
        UsageCase{"unknown_subcommand", {"frobnicate"}, "unknown subcommand 'frobnicate'"},
        UsageCase{"unknown_flag", {"train", "--bogus"}, "'--bogus'"},
        UsageCase{"unknown_flag_with_required_given",
                  {"train", "--urdf", kUrdf, "--out", "unused", "--steps", "5", "--bogus"},
                  "--bogus"},
        UsageCase{"missing_required_flag", {"train", "--urdf", kUrdf}, "--steps is required"},
        UsageCase{"no_subcommand", {}, "subcommand is required"},
        UsageCase{"eval_without_policy", {"eval"}, "--policy is required"},
        UsageCase{
            "eval_zero_episodes", {"eval", "--policy", "p.json", "--episodes", "0"}, "--episodes"},
        UsageCase{"render_width_out_of_range",
                  {"render", "--urdf", kUrdf, "--out", "unused", "--width", "5"},
                  "--width"},
        UsageCase{"options_without_file", {"train", "--options"}, "--options"}),
    [](const ::testing::TestParamInfo<UsageCase>& p) { return p.param.name; });

// ---- crawler eval ----

TEST(Eval, MissingPolicyIsOneLineNamingTheFile) {
  const std::string p = (kWork / "no_such_run" / "policy.json").string();
  expectOneLineError(crawler({"eval", "--policy", p}), p + ": cannot open", "missing");
}

TEST(Eval, CorruptPolicyIsOneLineNamingTheFile) {
  const fs::path dir = kWork / "corrupt";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"{\"format\": \"crawler-policy-1\", \"observation_size\": 3,", "not valid JSON"},
      {"{}", "'observation_size'"},
      {"[1, 2, 3]", "not a policy file"},
      {"{\"observation_size\": 3, \"action_size\": 2, \"parameters\": [1, 2]}", "has 2 parameters"},
      {"{\"observation_size\": 3, \"action_size\": 2, \"parameters_hex\": [\"zz\"]}",
       "'parameters_hex' value 'zz'"},
      // one source, the other checked: an edit of "parameters" is never silently ignored
      {"{\"observation_size\": 3, \"action_size\": 2, \"parameters\": [\"abc\"], "
       "\"parameters_hex\": [\"0x0p+0\"]}",
       "'parameters' holds a non-number: \"abc\""},
      {"{\"observation_size\": 3, \"action_size\": 2, \"parameters\": [1, 0], "
       "\"parameters_hex\": [\"0x0p+0\", \"0x0p+0\"]}",
       "'parameters' [0] = 1.0 but 'parameters_hex' holds 0.0: edit both"},
      {"{\"observation_size\": 3, \"action_size\": 2, \"parameters\": [1], "
       "\"parameters_hex\": [\"0x0p+0\", \"0x0p+0\"]}",
       "'parameters' has 1 values, 'parameters_hex' 2"}};
  int k = 0;
  for (const auto& [text, fragment] : cases) {
    const fs::path p = dir / ("policy_" + std::to_string(k++) + ".json");
    writeFile(p, text);
    expectOneLineError(crawler({"eval", "--policy", p.string()}), p.string() + ": ", text);
    expectOneLineError(crawler({"eval", "--policy", p.string()}), fragment, text);
  }
  expectOneLineError(crawler({"eval", "--policy", dir.string()}), dir.string() + ": is a folder",
                     "a folder");
}

TEST(Eval, PolicyForAnotherRobotIsOneLineError) {
  const std::string p = (trainedRun() / "policy.json").string();
  expectOneLineError(crawler({"eval", "--policy", p, "--urdf", kArm3}),
                     p + ": policy for S = 3, J = 2, but " + kArm3 + " has S = 4, J = 3", "arm3");
}

// Parses "mean X UNIT" from eval's summary line.
double printedMean(const std::string& out) {
  std::smatch m;
  const std::regex re(
      "episode value \\(mean reward per step\\): mean (-?[0-9.]+) cm/step, sd "
      "(-?[0-9.]+)");
  if (!std::regex_search(out, m, re)) return std::nan("");
  return std::stod(m[1]);
}

TEST(Eval, HappyPathPrintsMeanAndWritesEvalJson) {
  const std::string p = (trainedRun() / "policy.json").string();
  const fs::path out = kWork / "eval_happy";
  fs::remove_all(out);
  const Outcome r = crawler({"eval", "--policy", p, "--episodes", "5", "--steps", "10", "--seed",
                             "3", "--out", out.string()});
  expectOk(r, "eval");
  EXPECT_TRUE(r.err.empty()) << r.err;
  const double mean = printedMean(r.out);
  ASSERT_TRUE(std::isfinite(mean)) << r.out;
  EXPECT_NE(r.out.find("sampled actions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("env steps 50"), std::string::npos) << r.out;

  const json j = json::parse(slurp(out / "eval.json"));
  EXPECT_EQ(j["episodes"], 5);
  EXPECT_EQ(j["episode_steps"], 10);
  EXPECT_EQ(j["mode"], "sampled");
  EXPECT_EQ(j["unit"], "cm/step");
  EXPECT_EQ(j["seed"], 3u);
  ASSERT_EQ(j["values"].size(), 5u);
  double sum = 0.0, lo = 1e300, hi = -1e300;
  for (double v : j["values"]) sum += v, lo = std::min(lo, v), hi = std::max(hi, v);
  const double m = sum / 5.0;
  double sq = 0.0;
  for (double v : j["values"]) sq += (v - m) * (v - m);
  EXPECT_NEAR(j["mean"].get<double>(), m, 1e-12);
  EXPECT_NEAR(j["std"].get<double>(), std::sqrt(sq / 4.0), 1e-12);  // sample sd
  EXPECT_EQ(j["min"].get<double>(), lo);
  EXPECT_EQ(j["max"].get<double>(), hi);
  EXPECT_EQ(j["env_steps"], 50u);
  EXPECT_NEAR(mean, m, 6e-5) << "printed mean vs eval.json";
  EXPECT_EQ(j["options"]["seed"], 3u);
  EXPECT_EQ(j["options"]["episodes"], 5);
  EXPECT_EQ(j["options"]["mean"], false);
  EXPECT_NE(j["command_line"].get<std::string>().find("eval --policy"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "options.toml"));
  EXPECT_FALSE(fs::exists(out / "eval.json.tmp"));

  // The same seed gives the same episodes; another seed others.
  const Outcome again = crawler(
      {"eval", "--policy", p, "--episodes", "5", "--steps", "10", "--seed", "3", "--quiet"});
  expectOk(again, "eval again");
  EXPECT_TRUE(again.out.empty()) << "--quiet printed:\n" << again.out;
  const Outcome other =
      crawler({"eval", "--policy", p, "--episodes", "5", "--steps", "10", "--seed", "4"});
  expectOk(other, "eval seed 4");
  EXPECT_NE(printedMean(other.out), mean) << "seed 4 gave the same mean as seed 3";
}

TEST(Eval, FindsTheUrdfAsRenderDoes) {
  // Trained with a relative --urdf: policy.json names it by absolute path, so eval from another
  // folder finds it.
  const fs::path run = kWork / "relative";
  fs::remove_all(run);
  fs::create_directories(run);
  fs::copy_file(kUrdf, run / "crawler.urdf");
  expectOk(crawler({"train", "--urdf", "crawler.urdf", "--steps", "300", "--eval-every", "300",
                    "--population", "5", "--children", "2", "--out", "out", "--quiet"},
                   300.0, run),
           "train with a relative URDF");
  const std::string p = (run / "out" / "policy.json").string();
  EXPECT_EQ(json::parse(slurp(p))["urdf"], (run / "crawler.urdf").string());
  const Outcome r =
      crawler({"eval", "--policy", p, "--episodes", "2", "--out", "eval"}, 300.0, kWork);
  expectOk(r, "eval from another folder");
  EXPECT_EQ(json::parse(slurp(kWork / "eval" / "eval.json"))["urdf"],
            (run / "crawler.urdf").string());
  // An older policy file naming its URDF relative to its own folder: found beside it.
  json rel = json::parse(slurp(p));
  rel["urdf"] = "../crawler.urdf";
  writeFile(run / "out" / "relative.json", rel.dump());
  expectOk(crawler({"eval", "--policy", (run / "out" / "relative.json").string(), "--episodes",
                    "1", "--out", "eval_rel"},
                   300.0, kWork),
           "eval of a policy naming its URDF relative to its folder");
  EXPECT_TRUE(fs::equivalent(
      json::parse(slurp(kWork / "eval_rel" / "eval.json"))["urdf"].get<std::string>(),
      run / "crawler.urdf"));
  // A URDF found nowhere is a one-line error naming the policy file.
  json j = json::parse(slurp(p));
  j["urdf"] = "gone.urdf";
  writeFile(run / "gone.json", j.dump());
  expectOneLineError(crawler({"eval", "--policy", (run / "gone.json").string()}),
                     (run / "gone.json").string() + ": names URDF gone.urdf, which does not exist",
                     "gone");
  // A toy policy with --urdf: the sizes decide.
  j["urdf"] = "(toy)";
  writeFile(run / "toy.json", j.dump());
  expectOk(crawler({"eval", "--policy", (run / "toy.json").string(), "--urdf", kUrdf, "--episodes",
                    "1"}),
           "policy file says toy, --urdf given");
  fs::remove_all(run);
}

TEST(Eval, MeanActionIsDeterministic) {
  const std::string p = (trainedRun() / "policy.json").string();
  const fs::path out = kWork / "eval_mean";
  const Outcome r =
      crawler({"eval", "--policy", p, "--episodes", "3", "--mean", "--out", out.string()});
  expectOk(r, "eval --mean");
  EXPECT_NE(r.out.find("mean action"), std::string::npos) << r.out;
  const json j = json::parse(slurp(out / "eval.json"));
  EXPECT_EQ(j["mode"], "mean");
  EXPECT_EQ(j["std"].get<double>(), 0.0) << "CrawlerEnv is deterministic";
  EXPECT_EQ(j["min"].get<double>(), j["max"].get<double>());
  expectOneLineError(crawler({"eval", "--policy", p, "--mean", "--stochastic"}),
                     "--mean and --stochastic exclude each other", "both");
}

// ---- special files: every input path is a regular file or a one-line error, never a hang ----

TEST(SpecialFiles, DevicesFifosAndFoldersAreOneLineErrors) {
  const fs::path dir = kWork / ("special_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string notRegular = "is not a regular file";
  for (const std::string& bad : {std::string("/dev/zero"), fifo.string()}) {
    expectOneLineError(crawler({"inspect", bad}), bad + ": file: " + notRegular, "inspect " + bad);
    expectOneLineError(crawler({"gait", "--urdf", kUrdf, "--gait", bad}),
                       bad + ": gait file " + notRegular,
                       "gait " + bad);
    expectOneLineError(crawler({"--options", bad, "train", "--toy", "--steps", "5", "--out",
                                (dir / "never").string()}),
                       bad + ": cannot read the options file: " + notRegular, "options " + bad);
    expectOneLineError(crawler({"eval", "--policy", bad}), bad + ": " + notRegular, "eval " + bad);
    expectOneLineError(
        crawler({"experiment", "--config", bad, "--out", (dir / "never").string()}),
        bad + ": experiment config " + notRegular, "experiment " + bad);
  }
  expectOneLineError(crawler({"gait", "--urdf", kUrdf, "--gait", dir.string()}),
                     dir.string() + ": gait file is a folder, not a file", "gait DIR");
  expectOneLineError(crawler({"experiment", "--config", dir.string(), "--out",
                              (dir / "never").string()}),
                     dir.string() + ": experiment config is a folder, not a file",
                     "experiment --config DIR");
  EXPECT_FALSE(fs::exists(dir / "never"));
  fs::remove_all(dir);
}

TEST(Experiment, MissingUrdfIsNotFoundAndAFailedExperimentLeavesNoFolder) {
  const fs::path out = kWork / ("failed_experiment_" + std::to_string(::getpid()));
  fs::remove_all(out);
  expectOneLineError(crawler({"experiment", "--preset", "quick", "--urdf", "/nonexistent.urdf",
                              "--out", out.string()}),
                     "/nonexistent.urdf: URDF file not found", "missing urdf");
  EXPECT_FALSE(fs::exists(out));
  const fs::path bad = kWork / ("ceiling_for_another_robot_" + std::to_string(::getpid()) + ".json");
  std::string zeros = "0";  // (2 * 4 + 1) * 3 = 27 parameters: a valid policy, of another robot
  for (int k = 1; k < 27; ++k) zeros += ", 0";
  writeFile(bad, "{\"format\": \"crawler-policy-1\", \"observation_size\": 4, "
                 "\"action_size\": 3, \"parameters\": [" + zeros + "]}");
  expectOneLineError(crawler({"experiment", "--preset", "quick", "--ceiling", bad.string(),
                              "--out", out.string()}),
                     bad.string() + ": a sigmoid-gaussian policy for S = 4, J = 3, but",
                     "ceiling of another robot");
  EXPECT_FALSE(fs::exists(out)) << "only options.toml would be in it";
  fs::remove(bad);
}

// A preset over several robots: the robots' own flags refused, --robots checked, nothing
// written.
TEST(Experiment, SuiteFlagsAreCheckedBeforeAnyFolder) {
  const fs::path out = kWork / ("suite_flags_" + std::to_string(::getpid()));
  fs::remove_all(out);
  expectOneLineError(crawler({"experiment", "--preset", "robots", "--urdf",
                              kUrdf, "--out", out.string()}),
                     "robots.json: runs 8 robots, each with its own --urdf", "--urdf on a suite");
  expectOneLineError(crawler({"experiment", "--preset", "robots", "--robots", "crawler", "nope",
                              "--out", out.string()}),
                     "robots.json: no robot 'nope' in this experiment", "unknown robot");
  // a comma splits the list, as separate words do: the error names the unknown one alone
  expectOneLineError(crawler({"experiment", "--preset", "robots", "--robots", "crawler,nope",
                              "--out", out.string()}),
                     "robots.json: no robot 'nope' in this experiment", "comma-separated robots");
  expectOneLineError(crawler({"experiment", "--preset", "quick", "--methods", "sga,nope",
                              "--out", out.string()}),
                     "quick.json: no method 'nope' in this experiment", "comma-separated methods");
  expectOneLineError(crawler({"experiment", "--preset", "quick", "--robots", "crawler", "--out",
                              out.string()}),
                     "quick.json: runs one robot", "--robots on one experiment");
  EXPECT_FALSE(fs::exists(out));
}

// ---- search and gait ----

TEST(Search, GaitSearchWritesAGaitThatGaitPlays) {
  const fs::path out = kWork / ("search_gait_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const Outcome r = crawler({"search", "--urdf", kUrdf, "--space", "gait", "--steps", "2000",
                             "--population", "10", "--seed", "3", "--final-episodes", "3",
                             "--out", out.string(), "--quiet"});
  expectOk(r, "search --space gait");
  for (const char* f : {"gait.gait", "search.csv", "search.json", "options.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const json j = json::parse(slurp(out / "search.json"));
  // --steps is a hard cap: 9 rounds of 10 x 20 steps and 3 finalists x 20 steps fit in 2000
  EXPECT_EQ(j["env_steps"].get<std::uint64_t>(), 1860u);
  EXPECT_EQ(j["keyframes"].size(), 8u);  // 4 keyframes x 2 joints
  // the gait file plays back to the value the search reported (exact: no noise, one run)
  const Outcome g = crawler({"gait", "--urdf", kUrdf, "--gait", (out / "gait.gait").string(),
                             "--steps", "20", "--noise", "0.1", "--episodes", "3", "--trace"});
  expectOk(g, "gait of the searched gait");
  char want[64];
  std::snprintf(want, sizeof want, "mean reward %.3f", j["exact_value"].get<double>());
  EXPECT_NE(g.out.find(want), std::string::npos) << want << " not in\n" << g.out;
  EXPECT_NE(g.out.find("with noise sd 0.1"), std::string::npos) << g.out;
  EXPECT_NE(g.out.find("step  19"), std::string::npos) << "--trace prints every step\n" << g.out;
  fs::remove_all(out);
}

TEST(Search, PolicySearchWritesAPolicyThatEvalRuns) {
  const fs::path out = kWork / ("search_policy_" + std::to_string(::getpid()));
  fs::remove_all(out);
  expectOk(crawler({"search", "--urdf", kUrdf, "--space", "policy", "--steps", "1500",
                    "--population", "8", "--episodes", "2", "--final-episodes", "4", "--out",
                    out.string(), "--quiet"}),
           "search --space policy");
  const json j = json::parse(slurp(out / "search.json"));
  EXPECT_TRUE(j["best_value"].is_number());
  EXPECT_TRUE(j["mean_action_value"].is_number());
  const Outcome e = crawler({"eval", "--policy", (out / "policy.json").string(), "--episodes", "2"});
  expectOk(e, "eval of the searched policy");
  // the policy file's one format: the robot it was loaded as and the env it was found in
  const json pj = json::parse(slurp(out / "policy.json"));
  EXPECT_EQ(pj["robot"]["touch_links"], json::array());
  EXPECT_EQ(pj["env_config"]["physics_hz"], 240.0);
  EXPECT_EQ(pj["found_by"], "crawler search");
  EXPECT_TRUE(pj["best_value"].is_number());
  expectOneLineError(crawler({"search", "--space", "keyframes", "--out", out.string()}),
                     "--space", "bad space");
  expectOneLineError(crawler({"search", "--urdf", "/nonexistent.urdf", "--out", out.string()}),
                     "/nonexistent.urdf", "missing urdf");
  fs::remove_all(out);
}

TEST(Eval, ToyPolicyRunsOnTheToyEnv) {
  const fs::path run = kWork / "run_toy";
  fs::remove_all(run);
  expectOk(crawler({"train", "--toy", "--steps", "300", "--eval-every", "300", "--population", "5",
                    "--children", "2", "--out", run.string(), "--quiet"}),
           "train --toy");
  const Outcome r =
      crawler({"eval", "--policy", (run / "policy.json").string(), "--episodes", "4"});
  expectOk(r, "eval toy");
  EXPECT_NE(r.out.find("mean "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("env steps 80"), std::string::npos) << r.out;
}

// ---- the options file ----

// `name = value` lines of an options.toml, without comments.
std::vector<std::string> settings(const std::string& toml) {
  std::vector<std::string> out;
  for (const std::string& l : lines(toml))
    if (!l.empty() && l[0] != '#') out.push_back(l);
  return out;
}

TEST(OptionsFile, TrainWritesEveryOptionAndTheFileRepeatsTheRun) {
  const fs::path a = trainedRun(), b = kWork / "run_b", c = kWork / "run_c";
  const std::string toml = slurp(a / "options.toml");
  ASSERT_FALSE(toml.empty()) << "no " << a / "options.toml";
  EXPECT_FALSE(fs::exists(a / "options.toml.tmp"));
  const std::vector<std::string> s = settings(toml);
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.front(), "[train]");
  for (const char* expected :
       {"seed = 7", "population = 12", "children = 4", "steps = 1000", "eval-every = 500",
        "method = \"ga-is\"",  // a default
        "episode-steps = 20", "estimator = \"shelton\"", "quiet = true"})
    EXPECT_NE(std::find(s.begin(), s.end(), expected), s.end()) << expected << " not in\n" << toml;
  // an action, not a setting: repeating the run starts it
  EXPECT_EQ(toml.find("\nresume"), std::string::npos) << toml;
  // paths are absolute: the file repeats the run from any folder
  EXPECT_NE(std::find(s.begin(), s.end(), "urdf = \"" + kUrdf + "\""), s.end()) << toml;
  EXPECT_NE(toml.find("# command crawler train --urdf"), std::string::npos) << toml;
  EXPECT_NE(toml.find("# version "), std::string::npos) << toml;

  // Fed back, it repeats the run exactly.
  fs::remove_all(b);
  expectOk(crawler({"--options", (a / "options.toml").string(), "train", "--out", b.string()}),
           "train from options.toml");
  EXPECT_EQ(slurp(a / "curve.csv"), slurp(b / "curve.csv"));
  EXPECT_EQ(slurp(a / "checkpoint.bin"), slurp(b / "checkpoint.bin"));
  const json pa = json::parse(slurp(a / "policy.json")), pb = json::parse(slurp(b / "policy.json"));
  EXPECT_EQ(pa["parameters_hex"], pb["parameters_hex"]);
  EXPECT_EQ(pb["seed"], 7u);
  // ... and writes the same options but for --out.
  std::vector<std::string> sb = settings(slurp(b / "options.toml"));
  std::vector<std::string> sa = s;
  for (auto* v : {&sa, &sb})
    v->erase(std::remove_if(v->begin(), v->end(),
                            [](const std::string& l) { return l.rfind("out = ", 0) == 0; }),
             v->end());
  EXPECT_EQ(sa, sb);

  // Flags override the file, also given after the subcommand.
  fs::remove_all(c);
  expectOk(crawler({"train", "--options", (a / "options.toml").string(), "--out", c.string(),
                    "--seed", "8", "--steps", "600"}),
           "train from options.toml with overrides");
  const std::vector<std::string> sc = settings(slurp(c / "options.toml"));
  EXPECT_NE(std::find(sc.begin(), sc.end(), "seed = 8"), sc.end());
  EXPECT_NE(std::find(sc.begin(), sc.end(), "steps = 600"), sc.end());
  EXPECT_NE(std::find(sc.begin(), sc.end(), "population = 12"), sc.end());
  EXPECT_EQ(json::parse(slurp(c / "policy.json"))["seed"], 8u);
}

// Issue 23: numbers are read as written, from flags and from options files alike: "0600" is 600
// (CLI11 alone reads 384, octal), spaces around a value are accepted on both sides.
TEST(Numbers, LeadingZerosAreDecimalAndSpacesAroundAreAcceptedOnBothSides) {
  const fs::path a = kWork / "numbers_flags", b = kWork / "numbers_file";
  fs::remove_all(a);
  fs::remove_all(b);
  expectOk(crawler({"train", "--toy", "--steps", "0600", "--eval-every", " 300", "--seed", "07 ",
                    "--population", "010", "--out", a.string(), "--quiet"}),
           "train with leading zeros and spaces");
  const std::vector<std::string> s = settings(slurp(a / "options.toml"));
  for (const char* expected : {"steps = 600", "eval-every = 300", "seed = 7", "population = 10"})
    EXPECT_NE(std::find(s.begin(), s.end(), expected), s.end()) << expected;
  EXPECT_EQ(json::parse(slurp(a / "policy.json"))["seed"], 7u);
  const fs::path f = kWork / "numbers.toml";
  writeFile(f, "[train]\ntoy = true\nsteps = 0600\neval-every = 0300\nseed = 07\npopulation = 010\n"
               "quiet = true\n");
  expectOk(crawler({"--options", f.string(), "train", "--out", b.string()}),
           "train from an options file with leading zeros");
  EXPECT_EQ(slurp(a / "curve.csv"), slurp(b / "curve.csv"));
}

// Issue 24: a policy class is a choice; policy.json and the checkpoint carry it, eval replays it
// and --resume continues it.
TEST(PolicyClass, APeriodicPolicyTrainsReplaysAndResumes) {
  const fs::path a = kWork / "periodic_a", b = kWork / "periodic_b";
  fs::remove_all(a);
  fs::remove_all(b);
  expectOk(crawler({"train", "--toy", "--policy-class", "periodic-gaussian", "--steps", "1200",
                    "--eval-every", "600", "--out", a.string(), "--quiet"}),
           "train --policy-class periodic-gaussian");
  const json pj = json::parse(slurp(a / "policy.json"));
  EXPECT_EQ(pj["kind"], "periodic-gaussian");
  EXPECT_EQ(pj["parameters"].size(), 13u);  // the toy env: J = 2, T = 0: (6 + 0) 2 + 1
  const Outcome e = crawler({"eval", "--policy", (a / "policy.json").string(), "--episodes", "3"});
  expectOk(e, "eval of a periodic policy");
  // 600 steps, then resumed to 1200: the bytes of the run in one go
  expectOk(crawler({"train", "--toy", "--policy-class", "periodic-gaussian", "--steps", "600",
                    "--eval-every", "600", "--out", b.string(), "--quiet"}),
           "first half");
  expectOk(crawler({"train", "--toy", "--policy-class", "periodic-gaussian", "--steps", "1200",
                    "--eval-every", "600", "--out", b.string(), "--resume", "--quiet"}),
           "resumed");
  EXPECT_EQ(slurp(a / "curve.csv"), slurp(b / "curve.csv"));
  EXPECT_EQ(json::parse(slurp(b / "policy.json"))["parameters_hex"], pj["parameters_hex"]);
  const Outcome bad = crawler({"train", "--toy", "--policy-class", "cpg", "--steps", "600",
                               "--out", (kWork / "never").string()});
  expectOneLineError(bad, "--policy-class", "an unknown class");
}

TEST(Resume, AnEnvSettingNewerThanTheRunCountsAsItsDefault) {
  // A run recorded before max_tilt existed (its policy.json has no such env setting) resumes
  // with max_tilt at its default, and refuses another value, naming the flag.
  const fs::path run = kWork / ("resume_newer_" + std::to_string(::getpid()));
  fs::remove_all(run);
  const std::vector<std::string> train = {"train", "--urdf", kUrdf, "--population", "5",
                                          "--children", "2", "--eval-every", "300",
                                          "--eval-episodes", "2", "--out", run.string(), "--quiet"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = train;
    args.insert(args.end(), extra.begin(), extra.end());
    return crawler(args);
  };
  expectOk(with({"--steps", "300"}), "first part");
  json pj = json::parse(slurp(run / "policy.json"));
  ASSERT_TRUE(pj["env_config"].contains("max_tilt"));
  pj["env_config"].erase("max_tilt");
  writeFile(run / "policy.json", pj.dump(2) + "\n");
  expectOneLineError(with({"--steps", "600", "--resume", "--max-tilt", "45"}), "--max-tilt",
                     "another max_tilt than the run's default");
  expectOk(with({"--steps", "600", "--resume"}), "resumed with the setting at its default");
  fs::remove_all(run);
}

TEST(OptionsFile, EvalRoundTrip) {
  const std::string p = (trainedRun() / "policy.json").string();
  const fs::path e1 = kWork / "eval_rt1", e2 = kWork / "eval_rt2";
  expectOk(crawler({"eval", "--policy", p, "--episodes", "4", "--steps", "8", "--seed", "11",
                    "--out", e1.string(), "--quiet"}),
           "eval");
  expectOk(crawler({"--options", (e1 / "options.toml").string(), "eval", "--out", e2.string()}),
           "eval from options.toml");
  const json j1 = json::parse(slurp(e1 / "eval.json")), j2 = json::parse(slurp(e2 / "eval.json"));
  EXPECT_EQ(j1["values"], j2["values"]);
  EXPECT_EQ(j2["episodes"], 4);
  EXPECT_EQ(j2["seed"], 11u);
}

TEST(OptionsFile, HandWrittenFileWithSeveralSections) {
  const fs::path f = kWork / "hand" / "options.toml", out = kWork / "eval_hand";
  writeFile(f, "# my settings\n[eval]\npolicy = \"" + (trainedRun() / "policy.json").string() +
                   "\"\nepisodes = 3\nsteps = 6\nmean = true\n\n[train]\nsteps = 99\n");
  const Outcome r = crawler({"--options", f.string(), "eval", "--out", out.string()});
  expectOk(r, "eval from a hand-written file");
  const json j = json::parse(slurp(out / "eval.json"));
  EXPECT_EQ(j["episodes"], 3);
  EXPECT_EQ(j["episode_steps"], 6);
  EXPECT_EQ(j["mode"], "mean");
}

TEST(OptionsFile, RenderJsonHoldsTheEffectiveOptionsAndSeed) {
  const fs::path out = kWork / "render_rest";
  fs::remove_all(out);
  expectOk(crawler({"render", "--urdf", kUrdf, "--out", out.string(), "--width", "64", "--height",
                    "48", "--seed", "5", "--quiet"}),
           "render");
  const json j = json::parse(slurp(out / "render.json"));
  EXPECT_EQ(j["seed"], 5u);
  const json& o = j["options"];
  EXPECT_EQ(o["seed"], 5u);
  EXPECT_EQ(o["width"], 64);
  EXPECT_EQ(o["height"], 48);
  EXPECT_EQ(o["frames"], 150);  // a default
  EXPECT_EQ(o["fps"], 30.0);
  EXPECT_EQ(o["no-labels"], false);
  EXPECT_EQ(o["stochastic"], false);
  EXPECT_EQ(o["urdf"], kUrdf);
  EXPECT_TRUE(o["policy"].is_null());
  EXPECT_NE(j["command_line"].get<std::string>().find("render --urdf"), std::string::npos);
  const std::string toml = slurp(out / "options.toml");
  EXPECT_NE(toml.find("[render]\n"), std::string::npos) << toml;
  EXPECT_NE(toml.find("\nno-labels = false\n"), std::string::npos) << toml;
  EXPECT_NE(toml.find("\n# policy = (not set)\n"), std::string::npos) << toml;

  // A negated flag survives the round trip: --no-labels is written as `no-labels = true`.
  const fs::path nl = kWork / "render_no_labels", again = kWork / "render_no_labels_again";
  expectOk(crawler({"render", "--urdf", kUrdf, "--out", nl.string(), "--width", "64", "--height",
                    "48", "--no-labels", "--quiet"}),
           "render --no-labels");
  EXPECT_NE(slurp(nl / "options.toml").find("\nno-labels = true\n"), std::string::npos);
  expectOk(
      crawler({"--options", (nl / "options.toml").string(), "render", "--out", again.string()}),
      "render from options.toml");
  EXPECT_EQ(json::parse(slurp(again / "render.json"))["options"]["no-labels"], true);
  EXPECT_EQ(json::parse(slurp(again / "render.json"))["options"]["width"], 64);
}

TEST(OptionsFile, ExperimentConfigFlagStillMeansTheExperimentJson) {
  const std::string missing = (kWork / "no_such_experiment.json").string();
  expectOneLineError(
      crawler({"experiment", "--config", missing, "--out", (kWork / "exp").string()}), missing,
      "experiment --config");
  // ... also from an options file.
  const fs::path f = kWork / "exp_options.toml";
  writeFile(f, "[experiment]\nconfig = \"" + missing + "\"\nout = \"" + (kWork / "exp").string() +
                   "\"\n");
  expectOneLineError(crawler({"--options", f.string(), "experiment"}), missing,
                     "experiment from options file");
}

// Another robot through the experiment command: its own gait from assets/gaits/NAME.gait is the
// reference; a robot with no gait needs --gait or --threshold.
TEST(Experiment, UrdfSwapsTheRobotAndItsReferenceGait) {
  const std::string twin = std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler_twin.urdf";
  const fs::path out = kWork / ("exp_twin_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const Outcome r = crawler({"experiment", "--preset", "quick", "--urdf", twin, "--trials", "1",
                             "--steps", "300", "--methods", "sga", "--out", out.string(),
                             "--quiet"});
  expectOk(r, "experiment --urdf twin");
  const std::string cfg = slurp(out / "config.json");
  EXPECT_NE(cfg.find("crawler_twin.urdf"), std::string::npos) << cfg;
  EXPECT_NE(cfg.find("crawler_twin.gait"), std::string::npos) << cfg;
  fs::remove_all(out);

  const fs::path mine = kWork / "mybot.urdf";  // no assets/gaits/mybot.gait
  fs::copy_file(kUrdf, mine, fs::copy_options::overwrite_existing);
  expectOneLineError(crawler({"experiment", "--preset", "quick", "--urdf", mine.string(), "--out",
                              out.string()}),
                     "--gait FILE, --ceiling FILE or --threshold", "experiment on a robot without a gait");
  const Outcome t = crawler({"experiment", "--preset", "quick", "--urdf", mine.string(),
                             "--threshold", "1.0", "--trials", "1", "--steps", "300", "--methods",
                             "sga", "--out", out.string(), "--quiet"});
  expectOk(t, "experiment with --threshold");
  EXPECT_NE(slurp(out / "summary.json").find("\"threshold\": 1.0"), std::string::npos);
  fs::remove_all(out);
}

struct BadOptionsFile {
  std::string name, text, fragment;
};

void PrintTo(const BadOptionsFile& c, std::ostream* os) {
  *os << c.name;
}

class BadOptions : public ::testing::TestWithParam<BadOptionsFile> {};

TEST_P(BadOptions, OneLineErrorNamingTheFile) {
  const fs::path f = kWork / "bad_options" / (GetParam().name + ".toml");
  fs::remove(f);
  if (GetParam().name != "missing") writeFile(f, GetParam().text);
  const Outcome r = crawler(
      {"--options", f.string(), "train", "--urdf", kUrdf, "--out", (kWork / "never").string()});
  expectOneLineError(r, f.string() + ": ", GetParam().name);
  expectOneLineError(r, GetParam().fragment, GetParam().name);
  EXPECT_FALSE(fs::exists(kWork / "never"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadOptions,
    ::testing::Values(
        BadOptionsFile{"missing", "", "cannot read the options file"},
        BadOptionsFile{"unknown_key", "[train]\nsteps = 10\nstepz = 10\n",
                       "unknown option 'stepz' in section [train]"},
        BadOptionsFile{"unknown_section", "[trian]\nsteps = 10\n", "unknown section [trian]"},
        BadOptionsFile{"outside_section", "steps = 10\n", "'steps' is outside a [SUBCOMMAND]"},
        BadOptionsFile{"bad_number", "[train]\nsteps = abc\n", "--steps: value must be a decimal number, not 'abc'"},
        BadOptionsFile{"negative_budget", "[train]\nsteps = -1\n", "--steps: value must be in"},
        BadOptionsFile{"hex", "[train]\nsteps = 0x258\n", "--steps: value must be a decimal number"},
        BadOptionsFile{"nan_value", "[train]\nsteps = 10\ninit-stddev = nan\n",
                       "--init-stddev: value must be a decimal number, not 'nan'"},
        BadOptionsFile{"out_of_range", "[train]\nsteps = 10\npopulation = 1\n", "--population"},
        BadOptionsFile{"bad_choice", "[train]\nsteps = 10\nmethod = \"cma\"\n", "--method"},
        BadOptionsFile{"not_settable", "[train]\nsteps = 10\nhelp = true\n", "help"}),
    [](const ::testing::TestParamInfo<BadOptionsFile>& p) { return p.param.name; });

// ---- the training progress line ----

std::vector<std::string> progressRun(const std::string& tag) {
  const fs::path out = kWork / tag;
  fs::remove_all(out);
  return {"train",        "--urdf", kUrdf,        "--steps", "2000",  "--eval-every", "500",
          "--population", "12",     "--children", "4",       "--out", out.string()};
}

TEST(Progress, PipeGetsRecordLinesAndNoCarriageReturn) {
  const Outcome r = crawler(progressRun("progress_pipe"));
  expectOk(r, "train to a pipe");
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("ETA"), std::string::npos) << r.out;
  int records = 0;
  for (const std::string& l : lines(r.out)) records += l.rfind("steps ", 0) == 0;
  EXPECT_EQ(records, 5) << "one line per evaluation record (0, 520, 1000, 1520, 2000):\n" << r.out;
  EXPECT_NE(r.out.find("\ndone: "), std::string::npos) << r.out;
}

TEST(Progress, TerminalGetsALineUpdatedInPlace) {
  const Outcome r = crawlerOnTerminal(progressRun("progress_tty"));
  expectOk(r, "train on a terminal");
  // The terminal turns "\n" into "\r\n"; the progress line's own '\r' is followed by text.
  bool in_place = false;
  for (std::size_t i = r.out.find('\r'); i != std::string::npos; i = r.out.find('\r', i + 1))
    in_place |= i + 1 < r.out.size() && r.out[i + 1] != '\n';
  EXPECT_TRUE(in_place) << r.out;
  EXPECT_NE(r.out.find("ETA "), std::string::npos) << r.out;
  EXPECT_TRUE(
      std::regex_search(r.out, std::regex("\rsteps [0-9]+/2000 \\([0-9]+%\\)  gen [0-9]+  ")))
      << r.out;
  // The record lines are the same as off the terminal.
  for (const char* record :
       {"steps        0  eval ", "steps     1000  eval ", "steps     2000  eval ", "done: 2000"})
    EXPECT_NE(r.out.find(record), std::string::npos) << record << " not in\n" << r.out;

  const Outcome quiet = crawlerOnTerminal([] {
    auto a = progressRun("progress_tty_quiet");
    a.push_back("--quiet");
    return a;
  }());
  expectOk(quiet, "train --quiet on a terminal");
  EXPECT_TRUE(quiet.out.empty()) << quiet.out;
}


// inspect: the model as loaded, then the env of the given env flags as train builds it.
TEST(Inspect, ShowsTheModelAndWhereTheRobotSettlesWithTheEnvFlags) {
  const std::string q8 = std::string(CRAWLER_SOURCE_DIR) + "/robots/quadruped8.urdf";
  const Outcome legged = crawler({"inspect", q8});
  expectOk(legged, "inspect quadruped8");
  for (const char* line :
       {"actuated joints (action order) J = 8\n", "touch sensors T = 4\n",
        "policy class periodic-gaussian       parameters 81\n",
        // it stands on its four feet, and says so (the touch bits of decision 0)
        "\ntouching at rest: front_left_touch, front_right_touch, rear_left_touch, "
        "rear_right_touch\n",
        "  joint front_left_knee target -1.200 .. 0.300, rest action 0.800, at rest "})
    EXPECT_NE(legged.out.find(line), std::string::npos) << line << " not in\n" << legged.out;
  EXPECT_TRUE(std::regex_search(legged.out, std::regex("settled at rest \\(0\\.50 s; every reset "
                                                       "starts here\\): root at \\(.*\\) m, its z "
                                                       "axis [0-9.]+ deg from world up\n")))
      << legged.out;

  // the crawler's tip is in the air at rest; --action-range halves each servo's span
  const Outcome whole = crawler({"inspect", kUrdf});
  const Outcome half = crawler({"inspect", kUrdf, "--action-range", "0.5"});
  expectOk(whole, "inspect crawler");
  expectOk(half, "inspect crawler --action-range 0.5");
  EXPECT_NE(whole.out.find("\ntouching at rest: none\n"), std::string::npos) << whole.out;
  EXPECT_NE(whole.out.find("  joint elbow        target -0.900 .. 0.900, rest action 0.500"),
            std::string::npos)
      << whole.out;
  EXPECT_NE(half.out.find("  joint elbow        target -0.450 .. 0.450, rest action 0.500"),
            std::string::npos)
      << half.out;
  EXPECT_NE(half.out.find("actions (0 .. 1) command (action range 0.5):"), std::string::npos);

  // a bad env flag is refused as train refuses it
  expectOneLineError(crawler({"inspect", kUrdf, "--max-tilt", "0"}), "max_tilt",
                     "inspect --max-tilt 0");
}

}  // namespace
