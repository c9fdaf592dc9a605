#include "crawler/experiment/experiment.hpp"

#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "crawler/core/random.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/robot/robot_model.hpp"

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

// One file per process: ctest runs the tests of this binary in parallel processes, and two
// writing experiment_test_bad.json at once read each other's half-written file.
std::string writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(CRAWLER_BINARY_DIR) /
                     ("experiment_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

TEST(ThresholdRule, TopIsTheClassCeilingWhenThereIsOneElseTheHandGait) {
  Reference r;
  r.random_mean = 1.0;
  EXPECT_EQ(derivedThreshold(r, 0.5), std::nullopt);  // no top reference
  r.gait_mean = 5.0;
  EXPECT_DOUBLE_EQ(*derivedThreshold(r, 0.5), 3.0);  // 1 + 0.5 (5 - 1)
  r.ceiling_mean = 9.0;
  EXPECT_DOUBLE_EQ(*r.top(), 9.0);
  EXPECT_DOUBLE_EQ(*derivedThreshold(r, 0.5), 5.0);   // 1 + 0.5 (9 - 1)
  EXPECT_DOUBLE_EQ(*derivedThreshold(r, 0.25), 3.0);  // 1 + 0.25 (9 - 1)
  r.gait_mean.reset();
  EXPECT_DOUBLE_EQ(*derivedThreshold(r, 0.1), 1.8);  // a ceiling alone is enough
}

RunResult run(const std::string& method, int trial, std::vector<learn::Record> records) {
  RunResult r;
  r.method = method;
  r.trial = trial;
  r.records = std::move(records);
  return r;
}

// Hand-made curves, checkpoints every 1000 up to 3000; random 0, ceiling 8 (the gait's 100 is
// ignored): fractions 0.25, 0.5, 0.75 are thresholds 2, 4, 6; the threshold is 4.
//   ga-is mean curve 0, 3, 4, 17/3 (trial 2's 3100 record is past the budget);
//   naive-ga-1 mean curve 0, 2/3, 2, 3.
const SpeedupPair kPaper{"ga-is", "naive-ga-1"};

TEST(Speedups, PerTrialAndByFractionArithmetic) {
  Reference ref;
  ref.random_mean = 0.0;
  ref.gait_mean = 100.0;
  ref.ceiling_mean = 8.0;
  // runs out of order: trials are matched by RunResult::trial, other methods ignored
  const std::vector<RunResult> runs = {
      run("naive-ga-1", 2, {rec(0, 0), rec(1000, 0), rec(2000, 0), rec(3000, 0)}),
      run("ga-is", 2, {rec(0, 0), rec(1000, 1), rec(2000, 2), rec(3100, 9)}),
      run("naive-ga-1", 1, {rec(0, 0), rec(1000, 1), rec(2000, 2), rec(3000, 5)}),
      run("naive-ga-1", 0, {rec(0, 0), rec(1000, 1), rec(2000, 4), rec(3000, 4)}),
      run("sga", 0, {rec(0, 50)}),
      run("ga-is", 0, {rec(0, 0), rec(1000, 5), rec(2000, 6), rec(3000, 7)}),
      run("ga-is", 1, {rec(0, 0), rec(1000, 3), rec(2000, 4), rec(3000, 8)}),
  };
  const double threshold = *derivedThreshold(ref, 0.5);
  EXPECT_DOUBLE_EQ(threshold, 4.0);
  const Speedups s = computeSpeedups(runs, kPaper, ref, threshold, 1000, 3000);
  // mean curves: ga-is reaches 4 at 2000, naive-ga-1 never (3 at the budget)
  EXPECT_EQ(s.speedup, std::nullopt);
  ASSERT_TRUE(s.lower_bound);
  EXPECT_DOUBLE_EQ(*s.lower_bound, 1.5);  // 3000 / 2000
  // per trial: 0: 2000 / 1000; 1: 3000 / 2000; 2: ga-is only past the budget, naive never
  ASSERT_EQ(s.trials.size(), 3u);
  ASSERT_TRUE(s.trials[0] && s.trials[1]);
  EXPECT_DOUBLE_EQ(*s.trials[0], 2.0);
  EXPECT_DOUBLE_EQ(*s.trials[1], 1.5);
  EXPECT_EQ(s.trials[2], std::nullopt);
  EXPECT_EQ(s.trials_reaching_both, 2);
  ASSERT_TRUE(s.trials_median);
  EXPECT_DOUBLE_EQ(*s.trials_median, 1.75);  // even count: mean of the middle two
  ASSERT_EQ(s.by_fraction.size(), 3u);
  const FractionSpeedup &q = s.by_fraction[0], &h = s.by_fraction[1], &t = s.by_fraction[2];
  EXPECT_DOUBLE_EQ(q.fraction, 0.25);
  EXPECT_DOUBLE_EQ(q.threshold, 2.0);
  EXPECT_EQ(q.method_steps, std::optional<std::uint64_t>(1000));
  EXPECT_EQ(q.baseline_steps, std::optional<std::uint64_t>(2000));
  ASSERT_TRUE(q.speedup);
  EXPECT_DOUBLE_EQ(*q.speedup, 2.0);
  EXPECT_EQ(q.speedup_lower_bound, std::nullopt);
  // 0.5 is the threshold itself
  EXPECT_EQ(h.threshold, threshold);
  EXPECT_EQ(h.method_steps, std::optional<std::uint64_t>(2000));
  EXPECT_EQ(h.baseline_steps, std::nullopt);
  EXPECT_EQ(h.speedup, std::nullopt);
  EXPECT_EQ(h.speedup_lower_bound, s.lower_bound);
  EXPECT_DOUBLE_EQ(t.threshold, 6.0);
  EXPECT_EQ(t.method_steps, std::nullopt);
  EXPECT_EQ(t.baseline_steps, std::nullopt);
  EXPECT_EQ(t.speedup, std::nullopt);
  EXPECT_EQ(t.speedup_lower_bound, std::nullopt);

  // without the ceiling the top is the gait: thresholds 25, 50, 75, reached by neither
  ref.ceiling_mean.reset();
  const Speedups g = computeSpeedups(runs, kPaper, ref, threshold, 1000, 3000);
  ASSERT_EQ(g.by_fraction.size(), 3u);
  EXPECT_DOUBLE_EQ(g.by_fraction[1].threshold, 50.0);
  EXPECT_EQ(g.by_fraction[0].method_steps, std::nullopt);
  EXPECT_EQ(g.trials, s.trials);  // per-trial speedups are at the given threshold
  // no top reference: no fractions; no naive-ga-1: nothing
  ref.gait_mean.reset();
  EXPECT_TRUE(computeSpeedups(runs, kPaper, ref, threshold, 1000, 3000).by_fraction.empty());
  const std::vector<RunResult> only_ga_is(runs.begin() + 5, runs.end());
  const Speedups none = computeSpeedups(only_ga_is, kPaper, ref, threshold, 1000, 3000);
  EXPECT_EQ(none.speedup, std::nullopt);
  EXPECT_EQ(none.lower_bound, std::nullopt);
  EXPECT_TRUE(none.trials.empty());
  // the pair is data: the same arithmetic for any two methods, either way round
  const Speedups back = computeSpeedups(runs, {"naive-ga-1", "ga-is"}, ref, threshold, 1000, 3000);
  EXPECT_EQ(back.pair, (SpeedupPair{"naive-ga-1", "ga-is"}));
  EXPECT_EQ(back.speedup, std::nullopt);  // naive-ga-1's mean curve never reaches 4
  EXPECT_EQ(back.lower_bound, std::nullopt);
  ASSERT_EQ(back.trials.size(), 3u);
  EXPECT_DOUBLE_EQ(back.trials[0].value_or(0.0), 0.5);  // 1000 / 2000
}

TEST(Speedups, BothMeanCurvesReachingGiveTheRatio) {
  Reference ref;
  ref.gait_mean = 10.0;
  // trial 1 of ga-is is there at step 0: both reach it, but there is no ratio
  const std::vector<RunResult> runs = {
      run("ga-is", 0, {rec(0, 0), rec(500, 6), rec(1000, 6)}),
      run("naive-ga-1", 0, {rec(0, 0), rec(500, 1), rec(1000, 6)}),
      run("ga-is", 1, {rec(0, 6), rec(500, 6), rec(1000, 6)}),
      run("naive-ga-1", 1, {rec(0, 0), rec(500, 6), rec(1000, 6)}),
  };
  const Speedups s = computeSpeedups(runs, kPaper, ref, 5.0, 250, 1000);
  // mean curves: ga-is 3, 3, 6 (at 500); naive-ga-1 0, 0, 3.5, 3.5, 6 (at 1000)
  ASSERT_TRUE(s.speedup);
  EXPECT_DOUBLE_EQ(*s.speedup, 2.0);  // 1000 / 500
  EXPECT_EQ(s.lower_bound, std::nullopt);
  ASSERT_EQ(s.trials.size(), 2u);
  EXPECT_DOUBLE_EQ(s.trials[0].value_or(0.0), 2.0);
  EXPECT_EQ(s.trials[1], std::nullopt);
  EXPECT_EQ(s.trials_reaching_both, 2);
  EXPECT_DOUBLE_EQ(s.trials_median.value_or(0.0), 2.0);
}

// S = 3, J = 2: (2S+1) J = 14 parameters
std::string policyJson(int s, int j, int count) {
  std::string p;
  for (int k = 0; k < count; ++k) p += (k ? ", " : "") + std::string("\"0x1p-3\"");
  return R"({"format": "crawler-policy-1", "observation_size": )" + std::to_string(s) +
         R"(, "action_size": )" + std::to_string(j) + R"(, "parameters_hex": [)" + p + "]}";
}

void expectCeilingError(const std::string& path, const std::string& needle) {
  try {
    loadCeilingPolicy(path, policy::PolicyShape{3, 2}, "robot.urdf");
    ADD_FAILURE() << "no error for " << path;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(CeilingPolicy, LoadsExactlyAndErrorsNameTheFile) {
  const policy::SigmoidGaussianPolicy p =
      loadCeilingPolicy(writeTemp("ceiling_ok.json", policyJson(3, 2, 14)), {3, 2}, "robot.urdf");
  ASSERT_EQ(p.parameters().size(), 14);
  EXPECT_EQ(p.parameters()[13], 0.125);
  expectCeilingError(
      (fs::path(CRAWLER_BINARY_DIR) / "experiment_test_no_such_ceiling.json").string(),
      "cannot open");
  expectCeilingError(writeTemp("ceiling_bad.json", "{ not json"), "not valid JSON");
  // sizes of another robot: the message names both
  expectCeilingError(writeTemp("ceiling_sizes.json", policyJson(4, 2, 18)), "robot.urdf");
  expectCeilingError(writeTemp("ceiling_count.json", policyJson(3, 2, 13)), "13 parameters");
  expectCeilingError(writeTemp("ceiling_format.json", R"({"format": "crawler-policy-9"})"),
                     "format");
  expectCeilingError(writeTemp("ceiling_nosize.json", R"({"action_size": 2})"), "observation_size");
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

TEST(ExperimentConfig, AMethodCanLearnInAnotherPolicyClass) {
  const ExperimentConfig c = loadExperimentConfig(writeTemp(
      "policy_class.json", R"({"methods": {"p": {"method": "ga-is", "policy_class": "periodic-gaussian"},
                                           "g": {"method": "ga-is"}}})"));
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[0].policy_class, &policy::findPolicyClass("periodic-gaussian"));
  EXPECT_EQ(c.methods[1].policy_class, &policy::sigmoidGaussianClass());
}

TEST(ExperimentConfig, NumberErrorsNameTheLineOfTheirKey) {
  const std::string path = writeTemp("bad_line.json", "{\n  \"steps\": 3000,\n  \"eval\": {\n"
                                                      "    \"episodes\": 2,\n    \"every\": 0\n  },\n"
                                                      "  \"methods\": {\"g\": {\"method\": \"ga-is\"}}\n}\n");
  try {
    loadExperimentConfig(path);
    ADD_FAILURE() << "eval.every = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ":5: eval: every must be in [1, 1099511627776], not '0'");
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
  expectError(R"({"figure6": {"methods": ["h"]}, )" + ok_methods + "}", "'h' is not one of");
  expectError(R"({"figure6": {"methods": ["n"]}, "methods": {"n": {"method": "naive-ga"}}})",
              "is not a method that values candidates by estimate (method naive-ga");
  expectError(R"({"figure6": {"methods": "g"}, )" + ok_methods + "}", "methods");
  expectError(R"({"figure6": {"trials": 0}, )" + ok_methods + "}", "figure6: trials");
  // issue 23: one numeric rule for config files and flags (core/number_text.hpp)
  expectError(R"({"steps": -5, )" + ok_methods + "}", "steps must be in [1, 1099511627776], not '-5'");
  expectError(R"({"steps": 1e20, )" + ok_methods + "}", "steps must be a whole number");
  expectError(R"({"seed": -1, )" + ok_methods + "}", "seed must be in [0, 18446744073709551615]");
  expectError(R"({"trials": 1.5, )" + ok_methods + "}", "trials must be a whole number");
  expectError(R"({"eval": {"every": -1}, )" + ok_methods + "}", "eval: every must be in [1, ");
  expectError(R"({"figure6": {"steps": -1}, )" + ok_methods + "}", "figure6: steps must be in");
  expectError(R"({"env": {"physics_hz": "fast"}, )" + ok_methods + "}", "physics_hz must be a number");
  expectError(R"({"methods": {"g": {"method": "ga-is", "population": 3.0}}})",
              "population must be a whole number");
  expectError(R"({"methods": {"g": {"method": "ga-is", "policy_class": "cpg"}}})",
              "methods.g: unknown policy kind 'cpg'");
  expectError(R"({"methods": {"g": {"method": "ga-is", "archive": -1}}})", "archive");
  // speedup pairs name methods of the experiment
  expectError(R"({"speedup": [{"method": "g", "baseline": "naive-ga-1"}], )" + ok_methods + "}",
              ": speedup: 'naive-ga-1' is not one of the methods (g)");
  expectError(R"({"speedup": {"method": "g", "baseline": "g"}, )" + ok_methods + "}",
              ": speedup must be a list of {\"method\": NAME, \"baseline\": NAME}");
  expectError(R"({"speedup": [{"method": "g", "base": "g"}], )" + ok_methods + "}",
              "speedup must be a list");
  expectError(R"({"speedup": [{"method": "g", "baseline": "g"}], )" + ok_methods + "}",
              "speedup: 'g' against itself");
}

TEST(ExperimentConfig, SpeedupPairsComeFromThePresetElseTheyAreGaIsVsNaiveGa1) {
  const std::string dir = kSource + "/assets/experiments/";
  ExperimentConfig q = loadExperimentConfig(dir + "quick.json");
  EXPECT_FALSE(q.speedup);
  EXPECT_EQ(q.speedupPairs(), (std::vector<SpeedupPair>{{"ga-is", "naive-ga-1"}}));
  EXPECT_TRUE(loadExperimentConfig(dir + "episode-length.json").speedupPairs().empty());
  const ExperimentConfig two = loadExperimentConfig(writeTemp(
      "speedup_pairs.json",
      R"({"speedup": [{"method": "b", "baseline": "a"}, {"method": "a", "baseline": "b"}],
          "methods": {"a": {"method": "naive-ga"}, "b": {"method": "sga"}}})"));
  EXPECT_EQ(two.speedupPairs(), (std::vector<SpeedupPair>{{"b", "a"}, {"a", "b"}}));
  q.speedup = std::vector<SpeedupPair>{};  // none, though both methods are there
  EXPECT_TRUE(q.speedupPairs().empty());
  q.speedup = std::vector<SpeedupPair>{{"ga-is", "nope"}};
  EXPECT_THROW(q.validate(), std::invalid_argument);
}

TEST(Figure6Accuracy, CorrelationBiasAndErrorOverEveryTrialsChildren) {
  // two trials' children: IS values = real means + 0.1, so correlation 1, bias 0.1
  Figure6Data a, b;
  for (int k = 0; k < 4; ++k) {
    Figure6Child c;
    c.real_mean = 0.5 * k;
    c.is_value = c.real_mean + 0.1;
    c.ess = 2.0 + k;
    (k < 2 ? a : b).children.push_back(c);
  }
  const Figure6Accuracy acc = figure6Accuracy({a, b});
  EXPECT_EQ(acc.children, 4);
  EXPECT_NEAR(acc.correlation, 1.0, 1e-12);
  EXPECT_NEAR(acc.mean_bias, 0.1, 1e-12);
  EXPECT_NEAR(acc.mean_abs_error, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(acc.mean_ess, 3.5);
  // anti-correlated, zero-mean error: is = 1.5 - real
  for (auto* f : {&a, &b})
    for (auto& c : f->children) c.is_value = 1.5 - c.real_mean;
  const Figure6Accuracy anti = figure6Accuracy({a, b});
  EXPECT_NEAR(anti.correlation, -1.0, 1e-12);
  EXPECT_NEAR(anti.mean_bias, 0.0, 1e-12);
  EXPECT_NEAR(anti.mean_abs_error, (1.5 + 0.5 + 0.5 + 1.5) / 4, 1e-12);
  // constant IS values: no correlation to speak of
  for (auto* f : {&a, &b})
    for (auto& c : f->children) c.is_value = 1.0;
  EXPECT_TRUE(std::isnan(figure6Accuracy({a, b}).correlation));
  EXPECT_EQ(figure6Accuracy({}).children, 0);
}

TEST(ExperimentConfig, CeilingResolvesAgainstTheConfigFile) {
  const std::string path =
      writeTemp("ceiling_config.json", R"({"ceiling": "results/best/policy.json", "methods": )"
                                       R"({"g": {"method": "ga-is"}}})");
  const ExperimentConfig c = loadExperimentConfig(path);
  EXPECT_EQ(
      c.ceiling,
      (fs::path(CRAWLER_BINARY_DIR) / "results/best/policy.json").lexically_normal().string());
  expectError(R"({"ceiling": 3, "methods": {"g": {"method": "ga-is"}}})", "ceiling");
}

// Two experiments share a protocol: trials, budget, seed, evaluation and threshold rule.
void expectSameProtocol(const ExperimentConfig& a, const ExperimentConfig& b) {
  EXPECT_EQ(a.trials, b.trials);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.eval.every, b.eval.every);
  EXPECT_EQ(a.eval.episodes, b.eval.episodes);
  EXPECT_EQ(a.threshold_fraction, b.threshold_fraction);
}

TEST(ExperimentConfig, ShippedPresetsSayWhatTheDocsSay) {
  const std::string dir = kSource + "/assets/experiments/";
  const ExperimentConfig f5 = loadExperimentConfig(dir + "figure5.json");
  EXPECT_EQ(f5.trials, 10);
  EXPECT_EQ(f5.steps, 30000u);
  ASSERT_EQ(f5.methods.size(), 6u);
  for (const MethodSpec& m : f5.methods) {
    if (m.name == "ga-is") {
      EXPECT_EQ(m.config.method(), "ga-is");
      EXPECT_EQ(m.config.settingsAs<learn::GaSettings>().population, 30);
      EXPECT_EQ(m.config.settingsAs<learn::GaSettings>().children, 10);
      EXPECT_EQ(m.config.settingsAs<learn::GaSettings>().episode_steps, 20);
    } else if (m.name == "naive-ga-1") {
      EXPECT_EQ(m.config.settingsAs<learn::GaSettings>().episode_steps, 20);
    } else if (m.name == "naive-ga-2") {
      EXPECT_EQ(m.config.method(), "naive-ga");
      EXPECT_EQ(m.config.settingsAs<learn::GaSettings>().episode_steps, 600);
    } else if (m.name == "cmaes" || m.name == "xnes") {
      EXPECT_EQ(m.config.method(), m.name);  // the stock peers, their defaults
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
    per_decision += m.config.method() == "ga-is" &&
                    m.config.settingsAs<learn::GaIsSettings>().estimator == "per-decision";
  EXPECT_EQ(el.methods.size(), 9u);
  EXPECT_EQ(per_decision, 3);
  const ExperimentConfig iv = loadExperimentConfig(dir + "is-variants.json");
  EXPECT_EQ(iv.trials, 10);
  EXPECT_EQ(iv.steps, 30000u);
  int archives = 0, guards = 0;
  for (const MethodSpec& m : iv.methods) {
    if (m.config.method() != "ga-is") continue;
    const auto& g = m.config.settingsAs<learn::GaIsSettings>();
    if (m.name == "ga-is") {
      EXPECT_EQ(g.archive, 0);  // the paper's estimator
      EXPECT_EQ(g.children, 10);
    } else {
      EXPECT_EQ(g.archive, 1000);
      ++archives;
    }
    guards += g.ess_guard > 0.0;
  }
  EXPECT_EQ(archives, 4);
  EXPECT_EQ(guards, 1);
  EXPECT_EQ(iv.figure6.trials, 10);
  EXPECT_EQ(iv.figure6.methods, (std::vector<std::string>{"ga-is", "ga-is-archive-c50"}));
  // physics-120hz: episode-length's GA-IS M = 20 run, the physics rate halved and nothing else
  const ExperimentConfig hz = loadExperimentConfig(dir + "physics-120hz.json");
  EXPECT_EQ(hz.env.physics_hz, 120.0);
  EXPECT_EQ(el.env.physics_hz, 240.0);
  expectSameProtocol(hz, el);
  ASSERT_EQ(hz.methods.size(), 1u);
  const auto& g = hz.methods[0].config.settingsAs<learn::GaIsSettings>();
  EXPECT_EQ(hz.methods[0].name, "ga-is");
  EXPECT_EQ(g.episode_steps, 20);
  EXPECT_EQ(g.children, 10);
  EXPECT_EQ(g.archive, 0);
  // figure5-random-search: Figure 5's protocol, reference lines and seeds, random search alone
  const ExperimentConfig rs = loadExperimentConfig(dir + "figure5-random-search.json");
  EXPECT_EQ(rs.urdf, f5.urdf);
  EXPECT_EQ(rs.gait, f5.gait);
  EXPECT_EQ(rs.ceiling, f5.ceiling);
  expectSameProtocol(rs, f5);
  ASSERT_EQ(rs.methods.size(), 1u);
  EXPECT_EQ(rs.methods[0].config.method(), "random-search");
}

TEST(Transport, RunsRoundTripBitForBitAndAMalformedPayloadIsAnError) {
  RunResult a;
  a.method = "ga-is";
  a.trial = 3;
  a.seed = 0xfeedfacecafebeefULL;
  a.wall_seconds = 1.0 / 3.0;
  learn::Record rec;
  rec.env_steps = 640;
  rec.eval_mean = -0.1;
  rec.diagnostics[learn::kEssMin] = std::nan("");
  rec.faulted_episodes = 2;
  a.records = {rec, rec};
  a.state = std::string("learner\0state", 13);
  const std::string bytes = serializeRuns({{5, a}, {9, RunResult{}}});
  const auto back = parseRuns(bytes, "test");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, 5u);
  EXPECT_EQ(back[0].second.method, "ga-is");
  EXPECT_EQ(back[0].second.trial, 3);
  EXPECT_EQ(back[0].second.seed, a.seed);
  EXPECT_EQ(back[0].second.wall_seconds, a.wall_seconds);
  ASSERT_EQ(back[0].second.records.size(), 2u);
  EXPECT_TRUE(back[0].second.records[1] == rec);  // bit for bit, NaN included
  EXPECT_EQ(back[0].second.state, a.state);
  EXPECT_EQ(back[1].first, 9u);
  EXPECT_THROW(parseRuns(bytes.substr(0, bytes.size() - 3), "test"), std::runtime_error);
  EXPECT_THROW(parseRuns(bytes + "x", "test"), std::runtime_error);
  EXPECT_THROW(parseRuns("garbage", "test"), std::runtime_error);
}

// Two ranks in one process (threads and a mailbox instead of MPI): the outputs are the bytes of
// a one-process run, and rank 1 writes nothing.
class Mailbox {
 public:
  void put(std::string s) {
    std::lock_guard<std::mutex> l(m_);
    box_ = std::move(s);
    full_ = true;
    cv_.notify_all();
  }
  std::string take() {
    std::unique_lock<std::mutex> l(m_);
    cv_.wait(l, [&] { return full_; });
    return box_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::string box_;
  bool full_ = false;
};

class ThreadTransport : public Transport {
 public:
  ThreadTransport(int rank, Mailbox& box, Mailbox& broadcast)
      : rank_(rank), box_(box), broadcast_(broadcast) {}
  int rank() const override { return rank_; }
  int size() const override { return 2; }
  void sendToRoot(const std::string& bytes) override { box_.put(bytes); }
  std::string receiveFrom(int) override { return box_.take(); }
  std::string broadcastFromRoot(const std::string& bytes) override {
    if (rank_ == 0) broadcast_.put(bytes);
    return broadcast_.take();
  }

 private:
  int rank_;
  Mailbox& box_;
  Mailbox& broadcast_;
};

TEST(Transport, TwoRanksWriteTheBytesOfOneProcess) {
  ExperimentConfig c = loadExperimentConfig(kSource + "/assets/experiments/quick.json");
  c.trials = 1;
  c.steps = 1800;
  c.methods.erase(c.methods.begin() + 2, c.methods.end());  // ga-is, naive-ga-1
  const fs::path base = fs::path(CRAWLER_BINARY_DIR) / "experiment_test_transport";
  fs::remove_all(base);
  const ExperimentResult one = runExperiment(c, (base / "one").string(), 1);
  Mailbox box, broadcast;
  ThreadTransport r0(0, box, broadcast), r1(1, box, broadcast);
  ExperimentResult worker;
  std::thread t([&] { worker = runExperiment(c, (base / "rank1").string(), 1, {}, &r1); });
  const ExperimentResult root = runExperiment(c, (base / "two").string(), 1, {}, &r0);
  t.join();
  EXPECT_TRUE(worker.worker);
  EXPECT_FALSE(fs::exists(base / "rank1")) << "a rank > 0 wrote files";
  EXPECT_EQ(root.ranks, 2);
  ASSERT_EQ(root.runs.size(), one.runs.size());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // rank 1's trial (naive-ga-1's) written by rank 0 from the learner state it sent: the same
  // training run folder
  for (const char* f : {"summary.json", "curves.csv", "figure6.csv", "config.json",
                        "ga-is/trial_0/curve.csv", "naive-ga-1/trial_0/curve.csv",
                        "ga-is/trial_0/checkpoint.bin", "naive-ga-1/trial_0/checkpoint.bin",
                        "naive-ga-1/trial_0/policy.json"})
    EXPECT_EQ(slurp(base / "two" / f), slurp(base / "one" / f)) << f;
  EXPECT_FALSE(slurp(base / "two" / "summary.json").empty());
  fs::remove_all(base);
}

std::string slurpFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// --resume: finished trials are taken from the folder, an unfinished one continues from its
// checkpoint, missing and corrupt ones are run again (saying so, naming the file), and the
// outputs are the bytes of a run from scratch; on one process and on two ranks (rank 0 decides
// what is left and continues the unfinished trial). Each trial folder is a training run's.
TEST(ExperimentResume, ReusesFinishedRunsAndWritesTheBytesOfARunFromScratch) {
  ExperimentConfig c = loadExperimentConfig(kSource + "/assets/experiments/quick.json");
  c.trials = 2;
  c.steps = 1200;
  c.methods.erase(c.methods.begin() + 2, c.methods.end());  // ga-is, naive-ga-1
  c.figure6.steps = 700;
  c.figure6.trials = 2;  // Figure 6 of ga-is over both trials
  const fs::path base = fs::path(CRAWLER_BINARY_DIR) / "experiment_test_resume";
  fs::remove_all(base);
  const ExperimentResult scratch = runExperiment(c, (base / "scratch").string(), 2);
  for (const char* f : {"ga-is/trial_0/checkpoint.bin", "ga-is/trial_0/policy.json",
                        "naive-ga-1/trial_1/curve.csv", "naive-ga-1/trial_1/timing.json",
                        "ga-is/trial_0/figure6.bin", "ga-is/trial_1/figure6.bin"})
    EXPECT_TRUE(fs::exists(base / "scratch" / f)) << f;
  EXPECT_FALSE(fs::exists(base / "scratch" / "ga-is/trial_0/run.bin"));
  // a trial's policy file is `crawler train`'s: its robot by absolute path, its last evaluation
  const io::PolicyFile pf =
      io::loadPolicyFile((base / "scratch" / "naive-ga-1/trial_1/policy.json").string());
  EXPECT_EQ(pf.urdf, fs::absolute(c.urdf).lexically_normal().string());
  ASSERT_TRUE(pf.final_eval_mean);
  for (const RunResult& run : scratch.runs)
    if (run.method == "naive-ga-1" && run.trial == 1) {
      EXPECT_EQ(*pf.final_eval_mean, run.records.back().eval_mean);
    }

  // naive-ga-1 trial 0 as a kill leaves it: its checkpoint at 1000 of 1200 env steps
  auto stopEarly = [&](const fs::path& dir) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const MethodSpec& m = c.methods[1];
    const auto model = std::make_shared<const robot::RobotModel>(
        robot::loadUrdfFile(c.urdf, io::loadOptionsOf(c.robot)));
    env::CrawlerEnv e(model, c.env);
    learn::EnvPool pool(e);
    learn::LearnerConfig lc = m.config;
    lc.eval = c.eval;
    const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size(),
                                    m.policy_class};
    io::TrainingRun run = io::TrainingRun::start(dir, lc, shape, core::mixSeed(c.seed, 0),
                                                 c.steps, trialSubject(c, e));
    int iterations = 0;
    EXPECT_EQ(run.run(pool, c.steps, {}, [&](const learn::Learner&) { return ++iterations < 3; }),
              io::TrainingRun::End::Stopped);
    EXPECT_FALSE(run.finished(c.steps));
  };
  // what a killed experiment leaves: a trial whole, one stopped early, one corrupt ("one") or
  // without its checkpoint ("two"), one never started, no summary
  auto damaged = [&](const std::string& name) {
    const fs::path d = base / name;
    fs::copy(base / "scratch", d, fs::copy_options::recursive);
    stopEarly(d / "naive-ga-1/trial_0");
    if (name == "one") {
      std::string bytes = slurpFile(d / "ga-is/trial_1/checkpoint.bin");
      bytes[bytes.size() / 2] ^= 0x5a;
      std::ofstream(d / "ga-is/trial_1/checkpoint.bin", std::ios::binary) << bytes;
    } else {
      fs::remove(d / "ga-is/trial_1/checkpoint.bin");
    }
    fs::remove_all(d / "naive-ga-1/trial_1");
    // trial 1's Figure 6: corrupt in "one", another trial's data (trial 0's copied) in "two"
    if (name == "one") {
      std::string f6 = slurpFile(d / "ga-is/trial_1/figure6.bin");
      f6[f6.size() / 2] ^= 0x5a;
      std::ofstream(d / "ga-is/trial_1/figure6.bin", std::ios::binary) << f6;
    } else {
      fs::copy_file(d / "ga-is/trial_0/figure6.bin", d / "ga-is/trial_1/figure6.bin",
                    fs::copy_options::overwrite_existing);
    }
    for (const char* f :
         {"summary.json", "curves.csv", "figure6.csv", "timing.json", "figure6_trials.csv"})
      fs::remove(d / f);
    return d;
  };
  auto expectSameOutputs = [&](const fs::path& d) {
    std::vector<std::string> files{"summary.json", "curves.csv", "figure6.csv", "config.json",
                                   "figure6_trials.csv"};
    for (const char* trial : {"ga-is/trial_0/", "ga-is/trial_1/", "naive-ga-1/trial_0/",
                              "naive-ga-1/trial_1/"})
      for (const char* f : {"curve.csv", "checkpoint.bin", "policy.json"})
        files.push_back(std::string(trial) + f);
    for (const std::string& f : files)
      EXPECT_EQ(slurpFile(d / f), slurpFile(base / "scratch" / f)) << d << " " << f;
    EXPECT_FALSE(slurpFile(d / "summary.json").empty());
    EXPECT_TRUE(fs::exists(d / "naive-ga-1/trial_1/timing.json"));  // (it holds a wall time)
  };

  const fs::path one = damaged("one");
  std::vector<std::string> lines;
  const ExperimentResult r = runExperiment(
      c, one.string(), 2, [&](const std::string& l) { lines.push_back(l); }, nullptr, true);
  expectSameOutputs(one);
  auto said = [&](const std::string& what) {
    for (const std::string& l : lines)
      if (l.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(said((one / "ga-is/trial_1/checkpoint.bin").string() +
                   ": corrupt checkpoint (checksum mismatch): running it again"));
  EXPECT_TRUE(said((one / "ga-is/trial_1/figure6.bin").string() +
                   ": corrupt checkpoint (checksum mismatch): running it again"));
  // of 4 runs and 2 Figure-6 runs only ga-is trial 0's run and its Figure 6 are intact, and
  // naive-ga-1 trial 0 goes on from its checkpoint
  EXPECT_TRUE(said("resume: 2 of 6 runs already in " + one.string() +
                   ", continuing 1 from its checkpoint, running 3"));
  // a reused run is the stored one (its wall time too), not run again
  auto wallOf = [](const ExperimentResult& x) {
    for (const RunResult& run : x.runs)
      if (run.method == "ga-is" && run.trial == 0) return run.wall_seconds;
    return -1.0;
  };
  EXPECT_EQ(wallOf(r), wallOf(scratch));
  EXPECT_GT(wallOf(r), 0.0);

  // two ranks: rank 0 reads the folder, continues the unfinished trial and tells rank 1 what
  // is left
  const fs::path two = damaged("two");
  Mailbox box, broadcast;
  ThreadTransport r0(0, box, broadcast), r1(1, box, broadcast);
  std::thread t([&] { runExperiment(c, (base / "rank1").string(), 1, {}, &r1, true); });
  lines.clear();
  runExperiment(
      c, two.string(), 1, [&](const std::string& l) { lines.push_back(l); }, &r0, true);
  t.join();
  expectSameOutputs(two);
  EXPECT_TRUE(said((two / "ga-is/trial_1/figure6.bin").string() +
                   ": holds Figure 6 of ga-is trial 0, not of ga-is trial 1"));
  EXPECT_TRUE(said((two / "ga-is/trial_1/checkpoint.bin").string() +
                   ": missing (the run had not reached its first record): running it again"));
  EXPECT_TRUE(said("continuing 1 from its checkpoint"));
  EXPECT_FALSE(fs::exists(base / "rank1")) << "a rank > 0 wrote files";

  // a folder of an older crawler (a trial in run.bin): refused, naming the trial's folder
  std::ofstream(one / "naive-ga-1/trial_1/run.bin") << "old";
  try {
    runExperiment(c, one.string(), 1, {}, nullptr, true);
    ADD_FAILURE() << "resumed a folder with run.bin";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find((one / "naive-ga-1/trial_1").string() +
                                         ": a trial folder of an older crawler (run.bin)"),
              std::string::npos)
        << e.what();
  }
  fs::remove(one / "naive-ga-1/trial_1/run.bin");

  // another experiment in the folder: refused, naming config.json and the difference (a folder
  // without config.json starts from the beginning: cli_robustness_test's
  // AnExperimentKilledBeforeItsConfig...)
  ExperimentConfig other = c;
  other.steps = 1400;
  try {
    runExperiment(other, one.string(), 1, {}, nullptr, true);
    ADD_FAILURE() << "resumed with another budget";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((one / "config.json").string()), std::string::npos) << what;
    EXPECT_NE(what.find("/steps: 1200 there, 1400 now"), std::string::npos) << what;
  }

  // a folder written before an env setting existed (max_tilt, in config.json and in each
  // trial's policy.json): the setting counts as its default there, so it resumes, reusing
  // every run; another value of it is another experiment
  auto strip = [](const fs::path& file, const char* object) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurpFile(file));
    ASSERT_TRUE(j[object].contains("max_tilt")) << file;
    j[object].erase("max_tilt");
    std::ofstream(file, std::ios::binary) << j.dump(2) << "\n";
  };
  strip(one / "config.json", "env");
  for (const char* trial :
       {"ga-is/trial_0", "ga-is/trial_1", "naive-ga-1/trial_0", "naive-ga-1/trial_1"})
    strip(one / trial / "policy.json", "env_config");
  lines.clear();
  runExperiment(
      c, one.string(), 1, [&](const std::string& l) { lines.push_back(l); }, nullptr, true);
  EXPECT_TRUE(said("resume: 6 of 6 runs already in " + one.string())) << lines.front();
  ExperimentConfig tilted = c;
  tilted.env.max_tilt = 45.0;
  try {
    runExperiment(tilted, one.string(), 1, {}, nullptr, true);
    ADD_FAILURE() << "resumed with another max_tilt";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/env/max_tilt: 180.0 there, 45.0 now"), std::string::npos)
        << e.what();
  }
  fs::remove_all(base);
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
  // threshold = random + threshold_fraction (top - random), top = the class ceiling when the
  // preset has one, else the gait
  ASSERT_TRUE(r.reference.gait_mean);
  EXPECT_EQ(r.reference.ceiling_mean.has_value(), !c.ceiling.empty());
  const double top = r.reference.ceiling_mean ? *r.reference.ceiling_mean : *r.reference.gait_mean;
  EXPECT_NEAR(r.threshold,
              r.reference.random_mean + c.threshold_fraction * (top - r.reference.random_mean),
              1e-12);
  for (const char* k :
       {"speedup_lower_bound", "speedup_trials", "speedup_trials_median", "speedup_by_fraction"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_EQ(s["speedup_trials"].size(), std::size_t(c.trials));
  for (const char* f : {"0.25", "0.5", "0.75"})
    EXPECT_TRUE(s["speedup_by_fraction"].contains(f)) << f;
  EXPECT_TRUE(s["reference"].contains("class_ceiling_mean"));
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
  expectSameProtocol(back, c);
  EXPECT_EQ(back.random_policies, c.random_policies);
  EXPECT_EQ(back.env.physics_hz, c.env.physics_hz);
  EXPECT_EQ(fs::canonical(back.urdf), fs::canonical(c.urdf));
  ASSERT_EQ(back.methods.size(), c.methods.size());
  for (std::size_t k = 0; k < c.methods.size(); ++k) {
    EXPECT_EQ(back.methods[k].name, c.methods[k].name);
    EXPECT_TRUE(learn::sameConfig(back.methods[k].config, c.methods[k].config))
        << c.methods[k].name;
  }
  EXPECT_EQ(back.ceiling.empty(), c.ceiling.empty());
  // figure6: every child has an IS value and real episodes
  std::ifstream f6(out / "figure6.csv");
  int children = 0;
  for (std::string line; std::getline(f6, line);) ++children;
  EXPECT_EQ(children - 1, 10);
}

// Figure 6 for two GA-IS methods over two trials each: a figure per method, every child in
// figure6_trials.csv, the accuracy figures in summary.json (recomputed here from the CSV).
TEST(ExperimentIntegration, Figure6ExaminesSeveralMethodsAndTrials) {
  ExperimentConfig c = loadExperimentConfig(kSource + "/assets/experiments/quick.json");
  c.trials = 1;
  c.steps = 1000;
  c.eval = {500, 2, 20};
  c.random_policies = 2;
  std::vector<MethodSpec> kept;
  for (const MethodSpec& m : c.methods)
    if (m.name == "ga-is") kept.push_back(m);
  MethodSpec archive = kept.front();
  archive.name = "archive";
  archive.config.set("archive", 100);
  kept.push_back(archive);
  c.methods = kept;
  c.figure6 = {true, 700, 3, {"ga-is", "archive"}, 2};
  const fs::path out = fs::path(CRAWLER_BINARY_DIR) / "figure6_methods_out";
  fs::remove_all(out);
  const ExperimentResult r = runExperiment(c, out.string(), 2);
  ASSERT_EQ(r.figure6_trials.size(), 4u);
  ASSERT_TRUE(r.figure6());
  EXPECT_EQ(r.figure6()->method, "ga-is");
  EXPECT_EQ(r.figure6()->trial, 0);
  for (const char* f : {"figure6.csv", "figure6-archive.csv", "figure6_trials.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream all(out / "figure6_trials.csv");
  std::string line;
  std::getline(all, line);
  EXPECT_EQ(line.rfind("method,trial,", 0), 0u);
  std::map<std::string, std::vector<std::pair<double, double>>> rows;  // (is, real) per method
  while (std::getline(all, line)) {
    std::vector<std::string> cell;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) cell.push_back(x);
    ASSERT_EQ(cell.size(), 12u);
    rows[cell[0]].emplace_back(std::stod(cell[5]), std::stod(cell[8]));
  }
  EXPECT_EQ(rows["ga-is"].size(), 20u);  // 10 children x 2 trials
  EXPECT_EQ(rows["archive"].size(), 20u);
  std::ifstream sf(out / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(sf);
  for (const auto& [method, v] : rows) {
    double bias = 0.0;
    for (const auto& [is, real] : v) bias += is - real;
    EXPECT_NEAR(summary["figure6"][method]["mean_bias_is_minus_real"].get<double>(),
                bias / double(v.size()), 1e-8)
        << method;
    EXPECT_EQ(summary["figure6"][method]["children"].get<int>(), 20);
  }
  EXPECT_TRUE(summary["methods"]["archive"].contains("importance_sampling"));
}

// A ceiling in a tiny experiment: measured, the top of the threshold rule, in summary.json,
// config.json and the figure script.
TEST(ExperimentIntegration, ClassCeilingIsMeasuredAndTopsTheThreshold) {
  ExperimentConfig c = loadExperimentConfig(kSource + "/assets/experiments/quick.json");
  c.trials = 1;
  c.steps = 600;
  c.eval = {300, 2, 20};
  c.random_policies = 2;
  c.figure6.enabled = false;
  std::vector<MethodSpec> kept;
  for (const MethodSpec& m : c.methods)
    if (m.name == "ga-is" || m.name == "naive-ga-1") kept.push_back(m);
  c.methods = kept;
  c.speedup = std::vector<SpeedupPair>{{"naive-ga-1", "ga-is"}, kPaper};  // two pairs, as data
  const robot::RobotModel model = robot::loadUrdfFile(c.urdf);
  const policy::PolicyShape shape{model.observationSize(), model.actionSize()};
  c.ceiling = writeTemp("ceiling_run.json", policyJson(shape.observation_size, shape.action_size,
                                                       shape.parameterCount()));
  const fs::path out = fs::path(CRAWLER_BINARY_DIR) / "experiment_test_ceiling";
  fs::remove_all(out);
  std::vector<std::string> lines;
  const ExperimentResult r =
      runExperiment(c, out.string(), 2, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_TRUE(r.reference.ceiling_mean);
  ASSERT_TRUE(r.reference.gait_mean);
  EXPECT_DOUBLE_EQ(r.threshold, *derivedThreshold(r.reference, c.threshold_fraction));
  EXPECT_NEAR(r.threshold,
              r.reference.random_mean +
                  c.threshold_fraction * (*r.reference.ceiling_mean - r.reference.random_mean),
              1e-12);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.front().find("class ceiling"), std::string::npos) << lines.front();
  EXPECT_NE(lines.back().find("by fraction of the way to the class ceiling: 0.25"),
            std::string::npos)
      << lines.back();
  std::ifstream sf(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(sf);
  EXPECT_DOUBLE_EQ(s["reference"]["class_ceiling_mean"].get<double>(), *r.reference.ceiling_mean);
  EXPECT_NE(s["threshold_rule"].get<std::string>().find("class ceiling"), std::string::npos);
  EXPECT_DOUBLE_EQ(s["speedup_by_fraction"]["0.25"]["threshold"].get<double>(),
                   *derivedThreshold(r.reference, 0.25));
  // the first pair's keys at the top, named after it; the second under other_speedups
  ASSERT_EQ(r.speedups.size(), 2u);
  EXPECT_TRUE(s.contains("speedup_naive_ga_1_vs_ga_is"));
  EXPECT_FALSE(s.contains("speedup_ga_is_vs_naive_ga_1"));
  EXPECT_TRUE(s["speedup_by_fraction"]["0.25"].contains("naive_ga_1_steps"));
  EXPECT_EQ(s["speedup_rule"].get<std::string>().rfind("steps at which ga-is's mean curve", 0), 0u);
  const auto& paper = s["other_speedups"]["ga-is vs naive-ga-1"];
  EXPECT_TRUE(paper.contains("speedup_ga_is_vs_naive_ga_1"));
  EXPECT_EQ(paper["speedup_trials"].size(), 1u);
  EXPECT_EQ(paper["speedup_by_fraction"]["0.5"]["ga_is_steps"],
            s["speedup_by_fraction"]["0.5"]["ga_is_steps"]);
  std::ifstream gp(out / "figure5.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("class ceiling (search)"), std::string::npos);
  const ExperimentConfig back = loadExperimentConfig((out / "config.json").string());
  EXPECT_EQ(fs::canonical(back.ceiling), fs::canonical(c.ceiling));
  EXPECT_EQ(back.speedupPairs(), c.speedupPairs());
  // the ceiling is measured on its own seed stream: the same run gives the same value
  const ExperimentResult again = runExperiment(c, out.string(), 1);
  EXPECT_EQ(again.reference.ceiling_mean, r.reference.ceiling_mean);
}

}  // namespace
}  // namespace crawler::experiment
