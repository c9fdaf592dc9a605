#include "crawler/learn/naive_ga.hpp"

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

TEST(NaiveGa, EveryChildRunsItsOwnEpisode) {
  LearnerConfig c = toyConfig(Method::NaiveGa);
  NaiveGaLearner l(c, kToy, 1);
  env::ToyCrawlerEnv e;
  l.run(e, 600, {}, 1);
  EXPECT_EQ(l.envSteps(), 30u * 20u);  // N initial episodes
  l.run(e, 100000, {}, 3);
  EXPECT_EQ(l.envSteps(), 600u + 3u * 10u * 20u);  // C*M per generation
  for (double v : l.values()) EXPECT_TRUE(std::isfinite(v));
  // naive-GA-2: longer episodes
  c.ga.episode_steps = 600;
  NaiveGaLearner l2(c, kToy, 1);
  l2.run(e, 100000, {}, 2);
  EXPECT_EQ(l2.envSteps(), 30u * 600u + 10u * 600u);
}

TEST(NaiveGa, BestIsTheHighestOwnValue) {
  NaiveGaLearner l(toyConfig(Method::NaiveGa), kToy, 2);
  env::ToyCrawlerEnv e;
  l.run(e, 2000);
  double best = -1e300;
  for (double v : l.values()) best = std::max(best, v);
  EXPECT_EQ(l.bestValue(), best);
}

TEST(NaiveGa, ImprovesTheToyCrawlerFromARandomStart) {
  double gain = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    NaiveGaLearner l(toyConfig(Method::NaiveGa), kToy, seed);
    env::ToyCrawlerEnv e;
    l.run(e, 40000);
    gain += l.records().back().eval_mean - l.records().front().eval_mean;
  }
  // measured per-seed gains 0.05-0.3 at 40000 steps
  EXPECT_GT(gain / 3, 0.04);
}

}  // namespace
}  // namespace crawler::learn
