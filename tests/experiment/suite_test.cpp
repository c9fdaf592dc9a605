// Experiments over several robots (ExperimentSuite): the "robots" config, the shipped robots
// preset, the comparison's arithmetic, and a two-robot suite end to end.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "crawler/experiment/experiment.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::experiment {
namespace {

namespace fs = std::filesystem;
const std::string kSource = CRAWLER_SOURCE_DIR;

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(CRAWLER_BINARY_DIR) /
                     ("suite_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A suite of two robots; `extra` goes into the second robot's entry.
std::string twoRobots(const std::string& extra = "", const std::string& top = "") {
  const std::string robots = kSource + "/robots/";
  return R"({)" + top + R"("trials": 2, "steps": 3000, "env": {"touch_debounce": 3, "step_timeout": 0.75},
  "robots": {
    "one": {"urdf": ")" + robots + R"(crawler.urdf", "gait": ")" + kSource +
         R"(/assets/gaits/crawler.gait"},
    "two": {"urdf": ")" + robots + R"(crawler_cylinder.urdf", "threshold": 0.5)" + extra + R"(}
  },
  "methods": {"g": {"method": "ga-is"}, "r": {"method": "random-search"}}})";
}

// One trial of 300 steps of random search alone, per robot: cheap.
void cheapen(ExperimentSuite& s) {
  for (ExperimentConfig& c : s.configs) {
    c.trials = 1;
    c.steps = 300;
    c.eval = {100, 2, 20};
    c.random_policies = 2;
    c.figure6.enabled = false;
    c.methods.erase(c.methods.begin());
  }
}

void expectError(const std::string& text, const std::string& needle) {
  const std::string path = writeTemp("bad.json", text);
  try {
    loadExperimentSuite(path);
    ADD_FAILURE() << "no error for " << text;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path, 0), 0u) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(ExperimentSuite, EachRobotIsTheSharedKeysWithItsOwnOverThem) {
  const std::string path = writeTemp("two.json", twoRobots(R"(, "env": {"touch_debounce": 7})"));
  const ExperimentSuite s = loadExperimentSuite(path);
  ASSERT_EQ(s.robots, (std::vector<std::string>{"one", "two"}));
  ASSERT_EQ(s.configs.size(), 2u);
  const ExperimentConfig& one = s.configs[0];
  const ExperimentConfig& two = s.configs[1];
  EXPECT_EQ(fs::path(one.urdf).filename(), "crawler.urdf");
  EXPECT_EQ(fs::path(two.urdf).filename(), "crawler_cylinder.urdf");
  EXPECT_EQ(fs::path(one.gait).filename(), "crawler.gait");
  EXPECT_TRUE(two.gait.empty());
  EXPECT_FALSE(one.threshold.has_value());
  EXPECT_EQ(two.threshold, std::optional<double>(0.5));
  // the shared env, and the second robot's key over it (the other shared key kept)
  EXPECT_EQ(one.env.touch_debounce, 3);
  EXPECT_EQ(two.env.touch_debounce, 7);
  EXPECT_EQ(one.env.step_timeout, 0.75);
  EXPECT_EQ(two.env.step_timeout, 0.75);
  for (const ExperimentConfig& c : s.configs) {
    EXPECT_EQ(c.trials, 2);
    EXPECT_EQ(c.steps, 3000u);
    ASSERT_EQ(c.methods.size(), 2u);
    EXPECT_EQ(c.methods[1].config.method(), "random-search");
  }
  // one experiment is a suite of one, without robot names; a suite is not one experiment
  const ExperimentSuite single = loadExperimentSuite(kSource + "/assets/experiments/quick.json");
  EXPECT_TRUE(single.robots.empty());
  ASSERT_EQ(single.configs.size(), 1u);
  try {
    loadExperimentConfig(path);
    ADD_FAILURE() << "a suite loaded as one experiment";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("runs 2 robots"), std::string::npos) << e.what();
  }
}

TEST(ExperimentSuite, ErrorsNameTheFileAndTheRobot) {
  expectError(twoRobots(R"(, "gaitt": "x")"), "robots.two: unknown key 'gaitt'");
  expectError(twoRobots(R"(, "env": {"touch_debounce": -1})"), "robots.two: env");
  expectError(twoRobots("", R"("urdf": "x.urdf", )"), "'urdf' belongs in each robot's entry");
  expectError(R"({"robots": {}, "methods": {"g": {"method": "ga-is"}}})", "at least one robot");
  expectError(R"({"robots": {"a": {"gait": "g"}}, "methods": {"g": {"method": "ga-is"}}})",
              "robots.a: needs \"urdf\"");
  expectError(R"({"robots": {"../up": {"urdf": "u"}}, "methods": {"g": {"method": "ga-is"}}})",
              "bad robot name '../up'");
  expectError(R"({"robots": {"a": {"urdf": "u"}}, "methods": {}})", "robots.a: no methods");
}

TEST(ExperimentSuite, ShippedRobotsPresetRunsEveryMethodInEveryClassOnEveryShippedRobot) {
  const std::string dir = kSource + "/assets/experiments/";
  const ExperimentSuite s = loadExperimentSuite(dir + "robots.json");
  const ExperimentConfig f5 = loadExperimentConfig(dir + "figure5.json");
  std::vector<std::string> shipped;
  for (const auto& e : fs::directory_iterator(kSource + "/robots"))
    if (e.path().extension() == ".urdf") shipped.push_back(e.path().stem().string());
  std::sort(shipped.begin(), shipped.end());
  std::vector<std::string> names = s.robots;
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, shipped);
  for (std::size_t k = 0; k < s.configs.size(); ++k) {
    const ExperimentConfig& c = s.configs[k];
    EXPECT_EQ(fs::path(c.urdf).stem().string(), s.robots[k]);
    EXPECT_TRUE(fs::exists(c.urdf)) << c.urdf;
    EXPECT_TRUE(fs::exists(c.gait)) << c.gait;
    EXPECT_EQ(c.trials, 5);
    EXPECT_EQ(c.steps, f5.steps);
    EXPECT_EQ(c.eval.every, f5.eval.every);
    EXPECT_EQ(c.eval.episodes, f5.eval.episodes);
    EXPECT_EQ(c.threshold_fraction, f5.threshold_fraction);
    // six methods in each of the three classes, and the fine class's best GA-IS variant
    std::map<std::string, int> kinds, classes;
    for (const MethodSpec& m : c.methods) {
      ++kinds[m.config.method()];
      ++classes[m.policy_class->name()];
    }
    EXPECT_EQ(c.methods.size(), 19u);
    EXPECT_EQ(classes, (std::map<std::string, int>{{"sigmoid-gaussian", 6},
                                                   {"periodic-gaussian", 6},
                                                   {"periodic-gaussian-fine", 7}}));
    EXPECT_EQ(kinds, (std::map<std::string, int>{
                         {"ga-is", 7}, {"naive-ga", 3}, {"cmaes", 3}, {"xnes", 3},
                         {"random-search", 3}}));
  }
  // the crawler's references are Figure 5's
  EXPECT_EQ(s.configs[0].gait, f5.gait);
  EXPECT_EQ(s.configs[0].ceiling, f5.ceiling);
}

// The preset's fine-class rows are the committed runs': each method has the settings of the
// same-named method in the run that the README's tables come from, and the same protocol, so
// those runs are the preset's rows bit for bit (a trial's seed is the experiment's seed and the
// trial's number, whatever the other methods).
TEST(ExperimentSuite, ShippedRobotsPresetsFineClassRowsAreTheCommittedRuns) {
  const ExperimentSuite preset =
      loadExperimentSuite(kSource + "/assets/experiments/robots.json");
  const std::string results = kSource + "/assets/results/";
  const ExperimentSuite fine = loadExperimentSuite(results + "robots-fine/robots-fine.json");
  const ExperimentSuite variant = loadExperimentSuite(results + "robots-c500/robots-c500.json");
  const auto find = [](const ExperimentConfig& c, const std::string& name) -> const MethodSpec* {
    for (const MethodSpec& m : c.methods)
      if (m.name == name) return &m;
    return nullptr;
  };
  int compared = 0;
  for (std::size_t k = 0; k < preset.configs.size(); ++k) {
    const ExperimentConfig& c = preset.configs[k];
    for (const ExperimentSuite* run : {&fine, &variant}) {
      ASSERT_EQ(run->robots, preset.robots);
      const ExperimentConfig& r = run->configs[k];
      EXPECT_EQ(r.seed, c.seed);
      EXPECT_EQ(r.trials, c.trials);
      EXPECT_EQ(r.steps, c.steps);
      EXPECT_EQ(r.eval.every, c.eval.every);
      EXPECT_EQ(r.eval.episodes, c.eval.episodes);
      EXPECT_EQ(r.eval.episode_steps, c.eval.episode_steps);
      EXPECT_EQ(fs::canonical(r.urdf), fs::canonical(c.urdf));
      for (const MethodSpec& m : r.methods) {
        const MethodSpec* p = find(c, m.name);
        ASSERT_NE(p, nullptr) << m.name << " is not in the preset";
        EXPECT_EQ(p->policy_class, m.policy_class) << m.name;
        EXPECT_EQ(io::methodToJson(p->config).dump(), io::methodToJson(m.config).dump()) << m.name;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 8 * 7);
}

MethodSpec spec(const std::string& name, const std::string& method, const char* cls) {
  return {name, io::methodFromJson(name, {{"method", method}}), &policy::findPolicyClass(cls)};
}
MethodSummary summary(const std::string& name, double mean, double sd, int trials) {
  MethodSummary m;
  m.name = name;
  m.final_eval_mean = mean;
  m.final_eval_std = sd;
  m.trial_steps_to_threshold.resize(static_cast<std::size_t>(trials));
  return m;
}

TEST(ExperimentSuite, RowsCompareEachMethodWithRandomSearchOfItsClass) {
  ExperimentSuite s;
  s.robots = {"a", "b"};
  s.configs.resize(2);
  for (ExperimentConfig& c : s.configs)
    c.methods = {spec("g", "ga-is", "sigmoid-gaussian"), spec("r", "random-search", "sigmoid-gaussian"),
                 spec("gp", "ga-is", "periodic-gaussian"),
                 spec("rp", "random-search", "periodic-gaussian")};
  std::vector<ExperimentResult> results(2);
  results[0].reference.random_mean = 0.5;
  results[0].reference.gait_mean = 4.0;
  results[0].methods = {summary("g", 3.0, 1.0, 4), summary("r", 1.0, 2.0, 4),
                        summary("gp", 2.0, 0.0, 4), summary("rp", 2.0, 0.0, 4)};
  results[1].reference.gait_mean = 4.0;
  results[1].reference.ceiling_mean = 2.0;  // the top reference when there is one
  results[1].methods = {summary("g", 1.0, 1.0, 4), summary("r", 0.0, 0.0, 4),
                        summary("gp", 0.0, 1.0, 4), summary("rp", 0.0, 1.0, 4)};
  const std::vector<SuiteRow> rows = suiteRows(s, results);
  ASSERT_EQ(rows.size(), 8u);
  const SuiteRow& g = rows[0];
  EXPECT_EQ(g.robot, "a");
  EXPECT_EQ(g.method_kind, "ga-is");
  EXPECT_EQ(g.policy_class, "sigmoid-gaussian");
  EXPECT_EQ(g.trials, 4);
  EXPECT_DOUBLE_EQ(g.final_se, 0.5);
  EXPECT_EQ(g.versus, "r");
  EXPECT_NEAR(*g.ahead_se, 2.0 / std::sqrt(0.25 + 1.0), 1e-12);
  EXPECT_DOUBLE_EQ(*g.fraction_of_top, 0.75);
  EXPECT_DOUBLE_EQ(g.random_policy, 0.5);
  EXPECT_EQ(rows[1].versus, "");  // random search against no other
  EXPECT_EQ(rows[2].versus, "rp");
  EXPECT_FALSE(rows[2].ahead_se.has_value()) << "no spread, no standard error";
  EXPECT_EQ(rows[4].robot, "b");
  EXPECT_DOUBLE_EQ(*rows[4].fraction_of_top, 0.5);  // of the class ceiling, not the gait
  EXPECT_NEAR(*rows[4].ahead_se, 2.0, 1e-12);        // 1 / 0.5
  EXPECT_NEAR(*rows[6].ahead_se, 0.0, 1e-12);
  const std::string csv = suiteCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "robot,method,method_kind,policy_class,trials,final_mean,final_sd,final_se,"
            "steps_to_threshold,trials_reaching,random_policy,hand_gait,class_ceiling,"
            "fraction_of_top,versus,ahead_se");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_NE(csv.find("\na,g,ga-is,sigmoid-gaussian,4,3,1,0.5,,0,0.5,4,,0.75,r,1.788854382\n"),
            std::string::npos)
      << csv;
  // Each robot's best GA-IS variant, of either class: the highest final mean, not the first row.
  std::vector<SuiteRow> changed = rows;
  changed[6].final_mean = 1.5;  // b's periodic GA-IS above its paper-class GA-IS (1.0)
  const std::vector<SuiteRow> best = bestGaIsRows(s, changed);
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(best[0].robot + "/" + best[0].method, "a/g");
  EXPECT_EQ(best[1].robot + "/" + best[1].method, "b/gp");
  s.robots.push_back("c");  // a robot without rows has no best row
  EXPECT_EQ(bestGaIsRows(s, changed).size(), 2u);
}

// Each robot's folder is the experiment that robot alone gives, and the comparison is resumed
// to the same bytes.
TEST(ExperimentSuite, RunsEachRobotAsItsOwnExperimentAndComparesThem) {
  ExperimentSuite s = loadExperimentSuite(writeTemp("run.json", twoRobots()));
  cheapen(s);
  const fs::path base = fs::path(CRAWLER_BINARY_DIR) / ("suite_test_run_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const auto results = runExperimentSuite(s, (base / "suite").string(), 1);
  ASSERT_EQ(results.size(), 2u);
  runExperiment(s.configs[1], (base / "alone").string(), 1);
  for (const char* f : {"curves.csv", "r/trial_0/curve.csv"})
    EXPECT_EQ(slurp(base / "suite" / "two" / f), slurp(base / "alone" / f)) << f;
  EXPECT_TRUE(fs::exists(base / "suite" / "one" / "summary.json"));
  const std::string csv = slurp(base / "suite" / "robots.csv");
  EXPECT_EQ(csv, suiteCsv(suiteRows(s, results)));
  EXPECT_NE(csv.find("\none,r,random-search,sigmoid-gaussian,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\ntwo,r,random-search,"), std::string::npos) << csv;
  runExperimentSuite(s, (base / "suite").string(), 1, {}, nullptr, /*resume=*/true);
  EXPECT_EQ(slurp(base / "suite" / "robots.csv"), csv);
  fs::remove_all(base);
}

TEST(ExperimentSuite, RobotsWithOnlyAThresholdGetTheirTableWithoutAFigure) {
  // robots.png draws each value over its robot's top reference; with none anywhere the suite
  // still ends well: robots.csv written, no figure, a note saying why
  std::string text = twoRobots();
  const std::string gait = R"("gait": ")" + kSource + R"(/assets/gaits/crawler.gait")";
  text.replace(text.find(gait), gait.size(), R"("threshold": 0.25)");
  ExperimentSuite s = loadExperimentSuite(writeTemp("nofig.json", text));
  cheapen(s);
  const fs::path base =
      fs::path(CRAWLER_BINARY_DIR) / ("suite_test_nofig_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::vector<std::string> said;
  const auto results = runExperimentSuite(s, base.string(), 1,
                                          [&said](const std::string& l) { said.push_back(l); });
  ASSERT_EQ(results.size(), 2u);
  EXPECT_TRUE(fs::exists(base / "robots.csv"));
  EXPECT_FALSE(fs::exists(base / "robots.png"));
  ASSERT_FALSE(said.empty());
  EXPECT_NE(said.back().find("robots.png not drawn: no robot has a class ceiling or a hand gait"),
            std::string::npos)
      << said.back();
  fs::remove_all(base);
}

}  // namespace
}  // namespace crawler::experiment
