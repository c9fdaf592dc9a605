// Tests of lib/crawler/learn/search.hpp: the cross-entropy search behind `crawler search --space
// gait`, on analytic objectives with known optima and on the toy crawler, whose best 4-keyframe
// gait is known.
#include "crawler/learn/search.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/env_pool.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::learn {
namespace {

// The defaults, with noisyQuadratic's charges declared.
CemConfig quadraticConfig() {
  CemConfig cfg;
  cfg.candidate_steps = 1;
  cfg.final_steps = 10;
  return cfg;
}

// -|x - c|^2 plus N(0, noise^2), one "env step" per call (ten in the final pass).
SearchObjective noisyQuadratic(const Eigen::VectorXd& c, double noise) {
  return [c, noise](const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps, bool fin) {
    const int n = fin ? 10 : 1;
    double v = 0.0;
    for (int k = 0; k < n; ++k) v += -(x - c).squaredNorm() + noise * core::standardNormal(rng);
    steps += static_cast<std::uint64_t>(n);
    return v / n;
  };
}

TEST(Cem, FindsTheOptimumOfANoisyQuadratic) {
  Eigen::VectorXd c(5);
  c << 1.0, -2.0, 0.5, 3.0, -0.7;
  const CemConfig cfg = quadraticConfig();
  const CemResult r =
      crossEntropySearch(cfg, Eigen::VectorXd::Zero(5), noisyQuadratic(c, 0.1), 20000, 3);
  EXPECT_LT((r.best - c).cwiseAbs().maxCoeff(), 0.1) << r.best.transpose();
  EXPECT_NEAR(r.best_value, -(r.best - c).squaredNorm(), 3 * 0.1 / std::sqrt(10.0));
  // the budget is a hard cap: rounds are never cut and the final re-valuation (10 steps per
  // finalist) fits in it, so the search stops within one round of it and never passes it
  EXPECT_LE(r.env_steps, 20000u);
  EXPECT_GT(r.env_steps, 20000u - static_cast<std::uint64_t>(cfg.population));
  ASSERT_FALSE(r.rounds.empty());
  EXPECT_GT(r.rounds.back().elite_mean, r.rounds.front().elite_mean);
  EXPECT_LT(r.rounds.back().stddev_mean, cfg.init_stddev);
}

TEST(Cem, SameSeedSameSearchOtherSeedAnother) {
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(3, 0.4);
  auto run = [&](std::uint64_t seed) {
    return crossEntropySearch(quadraticConfig(), Eigen::VectorXd::Zero(3), noisyQuadratic(c, 0.5), 2000,
                              seed);
  };
  const CemResult a = run(1), b = run(1), d = run(2);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.best_value, b.best_value);
  EXPECT_NE(a.best, d.best);
}

TEST(Cem, ABudgetBelowOneRoundIsRefusedAndAnUndeclaredChargeIsCaught) {
  const CemConfig cfg = quadraticConfig();  // 40 x 1 + 6 x 10 = 100 env steps
  ASSERT_EQ(cemMinimumBudget(cfg), 100u);
  const Eigen::VectorXd c = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(crossEntropySearch(cfg, c, noisyQuadratic(c, 0.0), 100, 1).env_steps, 100u);
  try {
    crossEntropySearch(cfg, c, noisyQuadratic(c, 0.0), 99, 1);
    ADD_FAILURE() << "a budget of 99 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not cover one round (40 candidates x 1 steps) and "
                                         "the final re-valuation (6 x 10 steps) = 100 env steps"),
              std::string::npos)
        << e.what();
  }
  CemConfig undeclared = cfg;
  undeclared.final_steps = 5;  // noisyQuadratic charges 10
  EXPECT_THROW(crossEntropySearch(undeclared, c, noisyQuadratic(c, 0.0), 1000, 1), std::logic_error);
}

TEST(Cem, BoxBoundsHold) {
  CemConfig cfg = quadraticConfig();
  cfg.lower = 0.0;
  cfg.upper = 1.0;
  cfg.init_stddev = 0.3;
  const Eigen::VectorXd c(Eigen::Vector2d(1.5, 0.25));  // first optimum outside the box
  std::uint64_t outside = 0;
  const SearchObjective f = [&](const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps,
                                bool fin) {
    if (x.minCoeff() < 0.0 || x.maxCoeff() > 1.0) ++outside;
    return noisyQuadratic(c, 0.0)(x, rng, steps, fin);
  };
  const CemResult r = crossEntropySearch(cfg, Eigen::VectorXd::Constant(2, 0.5), f, 5000, 1);
  EXPECT_EQ(outside, 0u);
  EXPECT_NEAR(r.best[0], 1.0, 1e-3);
  EXPECT_NEAR(r.best[1], 0.25, 0.02);
}

TEST(Cem, BadConfigNamesTheField) {
  CemConfig cfg = quadraticConfig();
  cfg.population = 1;
  try {
    cfg.validate();
    FAIL() << "population 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("population"), std::string::npos);
  }
}

TEST(GaitEpisodes, WithoutNoiseTheyAreTheGaitRunWithNoiseTheyVary) {
  env::ToyCrawlerEnv e;
  const env::KeyframeGait gait(
      {Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1), Eigen::Vector2d(0, 0)});
  const double exact = env::runGait(e, gait, 40, 5).mean_reward;
  core::Rng rng(5);
  // the toy env's reset state comes from the seed, so compare runs from the same reset
  const GaitValues v = runGaitEpisodes(e, gait, 3, 40, 0.0, rng);
  ASSERT_EQ(v.values.size(), 3u);
  EXPECT_EQ(v.env_steps, 120u);
  for (double x : v.values) EXPECT_NEAR(x, exact, 0.02);  // only the first step's state differs
  const GaitValues noisy = runGaitEpisodes(e, gait, 50, 40, 0.1, rng);
  double lo = 1e9, hi = -1e9;
  for (double x : noisy.values) lo = std::min(lo, x), hi = std::max(hi, x);
  EXPECT_GT(hi - lo, 1e-3);
  EXPECT_LT(noisy.mean(), exact);  // noise on extreme targets shortens every swing
  EXPECT_THROW(runGaitEpisodes(e, gait, 1, 10, -1.0, rng), std::invalid_argument);
}

TEST(GaitEpisodes, FollowTheSeedLayoutAndGiveTheSameBitsOnThreads) {
  // episode k resets with seed 2k and draws its noise from Rng(seed 2k+1) (learn/rollout.hpp)
  env::ToyCrawlerEnv serial_env, first;
  const env::KeyframeGait gait = gaitFromVector((Eigen::VectorXd(8) << 0, 0, 1, 0, 1, 1, 0, 1).finished(), 2);
  core::Rng a(7), b(7), c(7);
  const GaitValues serial = runGaitEpisodes(serial_env, gait, 6, 20, 0.1, a);
  EnvPool pool(first, [] { return std::make_unique<env::ToyCrawlerEnv>(); }, 2);
  const GaitValues threaded = runGaitEpisodes(pool, gait, 6, 20, 0.1, b);
  EXPECT_EQ(serial.values, threaded.values);
  EXPECT_EQ(serial.env_steps, threaded.env_steps);
  EXPECT_EQ(a(), b()) << "the caller's engine ends in the same state";
  const std::vector<EpisodeSeeds> seeds = drawEpisodeSeeds(c, 6);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    // one episode alone, written out by hand with episode k's seeds: the same value
    env::ToyCrawlerEnv alone;
    const double expected = [&] {
      // the gait's noise for episode k comes from Rng(seeds[k].actions), its reset from seeds[k].reset
      core::Rng noise(seeds[k].actions);
      env::KeyframeGait g = gait;
      double sum = 0.0;
      alone.reset(seeds[k].reset);
      g.restart();
      for (int t = 0; t < 20; ++t) {
        Eigen::VectorXd act = g.action();
        for (Eigen::Index i = 0; i < act.size(); ++i) act[i] = policy::sampleTruncNormal(act[i], 0.1, noise);
        const env::StepResult r = alone.step(act);
        g.advance(r);
        sum += r.reward;
      }
      return sum / 20;
    }();
    EXPECT_EQ(serial.values[k], expected) << "episode " << k;
  }
}

TEST(GaitSearch, FindsTheToyCrawlersBestCycle) {
  // the best 4-step cycle of ToyCrawlerEnv earns 0.5 per step (env/toy_env.hpp)
  env::ToyCrawlerEnv e;
  CemConfig cfg;
  cfg.candidate_steps = cfg.final_steps = 2 * 20;
  cfg.lower = 0.0;
  cfg.upper = 1.0;
  cfg.init_stddev = 0.3;
  cfg.extra_stddev = 0.05;
  const SearchObjective f = [&](const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps,
                                bool) {
    const GaitValues v = runGaitEpisodes(e, gaitFromVector(x, 2), 2, 20, 0.0, rng);
    steps += v.env_steps;
    return v.mean();
  };
  const CemResult r = crossEntropySearch(cfg, Eigen::VectorXd::Constant(8, 0.5), f, 60000, 2);
  std::printf("  toy gait search: %.3f per step (best cycle 0.5)\n", r.best_value);
  EXPECT_GT(r.best_value, 0.45) << r.best.transpose();
}

// The gait space's driver values a round at once (gaitObjective: learn::runGaitEpisodes of every
// candidate on an EnvPool): on 2 threads the same search, bit for bit, as one candidate
// after another on one env. (The policy space is the method cem: tests/learn/cem_test.cpp.)
TEST(GaitSearch, ARoundOnTwoThreadsIsTheSerialSearch) {
  CemConfig cfg;
  cfg.population = 10;
  cfg.candidate_steps = cfg.final_steps = 2 * 20;
  cfg.lower = 0.0;
  cfg.upper = 1.0;
  cfg.init_stddev = 0.3;
  env::ToyCrawlerEnv serial_env, first;
  const SearchObjective one = [&](const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps,
                                  bool) {
    const GaitValues v = runGaitEpisodes(serial_env, gaitFromVector(x, 2), 2, 20, 0.1, rng);
    steps += v.env_steps;
    return v.mean();
  };
  EnvPool pool(first, [] { return std::make_unique<env::ToyCrawlerEnv>(); }, 2);
  const BatchObjective batch = gaitObjective(pool, 2, 2, 2, 20, 0.1);
  const Eigen::VectorXd init = Eigen::VectorXd::Constant(8, 0.5);
  const CemResult a = crossEntropySearch(cfg, init, one, 5000, 4);
  const CemResult b = crossEntropySearch(cfg, init, batch, 5000, 4);
  ASSERT_EQ(a.rounds.size(), b.rounds.size());
  EXPECT_EQ(a.rounds.size(), 12u);  // rounds of 400 while the 3 x 40 re-valuation fits
  for (std::size_t k = 0; k < a.rounds.size(); ++k) {
    EXPECT_EQ(a.rounds[k].elite_mean, b.rounds[k].elite_mean) << k;
    EXPECT_EQ(a.rounds[k].stddev_mean, b.rounds[k].stddev_mean) << k;
  }
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.best_value, b.best_value);
  EXPECT_EQ(a.env_steps, b.env_steps);
}

}  // namespace
}  // namespace crawler::learn
