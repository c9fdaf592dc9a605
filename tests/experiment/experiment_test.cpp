#include "experiment/experiment.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace crawler::experiment {
namespace {

namespace fs = std::filesystem;
const std::string kSource = CRAWLER_SOURCE_DIR;

learn::Record rec(std::uint64_t steps, double value) {
  learn::Record r;
  r.env_steps = steps;
  r.eval_mean = value;
  return r;
}

TEST(Aggregate, CurveValueIsTheLastRecordAtOrBeforeEachCheckpoint) {
  RunResult a, b;
  // a: records at 0, 1040 (a generation overshoots 1000), 2000
  a.records = {rec(0, 1.0), rec(1040, 3.0), rec(2000, 5.0)};
  b.records = {rec(0, 2.0), rec(1000, 2.0), rec(2000, 1.0)};
  const auto curve = aggregate({&a, &b}, 1000, 2000);
  ASSERT_EQ(curve.size(), 3u);
  EXPECT_EQ(curve[0].env_steps, 0u);
  EXPECT_DOUBLE_EQ(curve[0].mean, 1.5);
  // at 1000, run a is still at its 0-step value (its 1040 record is after the checkpoint)
  EXPECT_DOUBLE_EQ(curve[1].mean, 1.5);
  EXPECT_DOUBLE_EQ(curve[1].min, 1.0);
  EXPECT_DOUBLE_EQ(curve[1].max, 2.0);
  EXPECT_DOUBLE_EQ(curve[2].mean, 3.0);
  EXPECT_NEAR(curve[2].std, std::sqrt(8.0), 1e-12);  // sample sd of {5, 1}
  EXPECT_EQ(firstReaching(curve, 3.0), std::optional<std::uint64_t>(2000));
  EXPECT_EQ(firstReaching(curve, 3.01), std::nullopt);
  EXPECT_EQ(firstReaching(a.records, 2.5), std::optional<std::uint64_t>(1040));
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(CRAWLER_BINARY_DIR) / ("experiment_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

void expectError(const std::string& text, const std::string& needle) {
  const std::string path = writeTemp("bad.json", text);
  try {
    loadExperimentConfig(path);
    ADD_FAILURE() << "no error for " << text;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(ExperimentConfig, ErrorsNameTheFileAndTheKey) {
  const std::string ok_methods = R"("methods": {"g": {"method": "ga-is"}})";
  expectError("{ not json", "");
  expectError(R"({"trials": 2, "bogus": 1, )" + ok_methods + "}", "bogus");
  expectError(R"({"trials": "two", )" + ok_methods + "}", "trials");
  expectError(R"({"methods": {"g": {"method": "simulated-annealing"}}})", "simulated-annealing");
  expectError(R"({"methods": {"g": {"method": "ga-is", "estimator": "magic"}}})", "magic");
  expectError(R"({"threshold_fraction": 1.5, )" + ok_methods + "}", "threshold_fraction");
  expectError(R"({"methods": {}})", "no methods");
}

TEST(ExperimentConfig, ShippedPresetsSayWhatTheDocsSay) {
  const std::string dir = kSource + "/assets/experiments/";
  const ExperimentConfig f5 = loadExperimentConfig(dir + "figure5.json");
  EXPECT_EQ(f5.trials, 10);
  EXPECT_EQ(f5.steps, 30000u);
  ASSERT_EQ(f5.methods.size(), 4u);
  for (const MethodSpec& m : f5.methods) {
    if (m.name == "ga-is") {
      EXPECT_EQ(m.config.method, learn::Method::GaIs);
      EXPECT_EQ(m.config.ga.population, 30);
      EXPECT_EQ(m.config.ga.children, 10);
      EXPECT_EQ(m.config.ga.episode_steps, 20);
    } else if (m.name == "naive-ga-1") {
      EXPECT_EQ(m.config.ga.episode_steps, 20);
    } else if (m.name == "naive-ga-2") {
      EXPECT_EQ(m.config.method, learn::Method::NaiveGa);
      EXPECT_EQ(m.config.ga.episode_steps, 600);
    } else {
      EXPECT_EQ(m.name, "sga");
    }
  }
  EXPECT_TRUE(fs::exists(f5.urdf)) << f5.urdf << ": paths resolve against the preset's folder";
  const ExperimentConfig q = loadExperimentConfig(dir + "quick.json");
  EXPECT_EQ(q.methods.size(), 4u);
  const ExperimentConfig el = loadExperimentConfig(dir + "episode-length.json");
  int per_decision = 0;
  for (const MethodSpec& m : el.methods)
    per_decision += m.config.ga.estimator == learn::Estimator::PerDecision;
  EXPECT_EQ(el.methods.size(), 9u);
  EXPECT_EQ(per_decision, 3);
}

// The quick preset end to end (2 trials x 4 methods, 3000 steps): every promised file, the
// summary's keys, the curves' shape, and the numbers' consistency with the per-trial curves.
TEST(ExperimentIntegration, QuickPresetWritesEveryOutput) {
  ExperimentConfig c = loadExperimentConfig(kSource + "/assets/experiments/quick.json");
  const fs::path out = fs::path(CRAWLER_BINARY_DIR) / "experiment_test_quick";
  fs::remove_all(out);
  std::vector<std::string> lines;
  const ExperimentResult r =
      runExperiment(c, out.string(), 2, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(r.runs.size(), 8u);
  for (const MethodSpec& m : c.methods)
    for (int k = 0; k < c.trials; ++k)
      EXPECT_TRUE(fs::exists(out / m.name / ("trial_" + std::to_string(k)) / "curve.csv"))
          << m.name << " " << k;
  for (const char* f : {"curves.csv", "summary.json", "config.json", "figure6.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    EXPECT_GT(fs::file_size(out / "figure5.png"), 1000u);
    EXPECT_GT(fs::file_size(out / "figure6.png"), 1000u);
  }
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path() << ": a temporary file was left";
  std::ifstream sf(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(sf);
  for (const char* k : {"threshold", "methods", "speedup_ga_is_vs_naive_ga_1"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_DOUBLE_EQ(s["threshold"].get<double>(), r.threshold);
  // threshold = random + 0.1 (gait - random)
  ASSERT_TRUE(r.reference.gait_mean);
  EXPECT_NEAR(r.threshold,
              r.reference.random_mean + 0.1 * (*r.reference.gait_mean - r.reference.random_mean),
              1e-12);
  for (const MethodSpec& m : c.methods) {
    const auto& jm = s["methods"][m.name];
    for (const char* k : {"steps_to_threshold", "trial_steps_to_threshold", "final_eval_mean"})
      EXPECT_TRUE(jm.contains(k)) << m.name << " " << k;
    EXPECT_EQ(jm["trial_steps_to_threshold"].size(), std::size_t(c.trials));
    // final_eval_mean = mean over trials of each trial's curve value at the budget
    double sum = 0.0;
    for (const RunResult& run : r.runs) {
      if (run.method != m.name) continue;
      double v = run.records.front().eval_mean;
      for (const auto& rec : run.records)
        if (rec.env_steps <= c.steps) v = rec.eval_mean;
      sum += v;
    }
    EXPECT_NEAR(jm["final_eval_mean"].get<double>(), sum / c.trials, 1e-12) << m.name;
  }
  // curves.csv: header + methods x (budget / every + 1) rows
  std::ifstream cf(out / "curves.csv");
  int rows = 0;
  for (std::string line; std::getline(cf, line);) ++rows;
  EXPECT_EQ(rows, 1 + 4 * int(c.steps / c.eval.every + 1));
  // config.json is the effective experiment in the config-file format: it loads back equal
  const ExperimentConfig back = loadExperimentConfig((out / "config.json").string());
  EXPECT_EQ(back.trials, c.trials);
  EXPECT_EQ(back.steps, c.steps);
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.threshold_fraction, c.threshold_fraction);
  EXPECT_EQ(back.random_policies, c.random_policies);
  EXPECT_EQ(back.env.physics_hz, c.env.physics_hz);
  EXPECT_EQ(fs::canonical(back.urdf), fs::canonical(c.urdf));
  ASSERT_EQ(back.methods.size(), c.methods.size());
  for (std::size_t k = 0; k < c.methods.size(); ++k) {
    EXPECT_EQ(back.methods[k].name, c.methods[k].name);
    EXPECT_TRUE(learn::sameConfig(back.methods[k].config, c.methods[k].config))
        << c.methods[k].name;
  }
  // figure6: every child has an IS value and real episodes
  std::ifstream f6(out / "figure6.csv");
  int children = 0;
  for (std::string line; std::getline(f6, line);) ++children;
  EXPECT_EQ(children - 1, 10);
}

}  // namespace
}  // namespace crawler::experiment
