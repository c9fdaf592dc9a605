// The naive GA: MggGa with the episode valuation.
#include <cstdio>

#include <gtest/gtest.h>

#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/env/toy_env.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

TEST(NaiveGa, EveryChildRunsItsOwnEpisode) {
  LearnerConfig c = toyConfig("naive-ga");
  Learner l(c, kToy, 1);
  env::ToyCrawlerEnv e;
  l.run(e, 600, {}, 1);
  EXPECT_EQ(l.envSteps(), 30u * 20u);  // N initial episodes
  l.run(e, 100000, {}, 3);
  EXPECT_EQ(l.envSteps(), 600u + 3u * 10u * 20u);  // C*M per generation
  for (const is::Estimate& v : l.algorithmAs<MggGa>().memberEstimates()) EXPECT_TRUE(std::isfinite(v.value));
  // naive-GA-2: longer episodes
  c.set("episode_steps", 600);
  Learner l2(c, kToy, 1);
  l2.run(e, 100000, {}, 2);
  EXPECT_EQ(l2.envSteps(), 30u * 600u + 10u * 600u);
}

TEST(NaiveGa, BestIsTheHighestOwnValue) {
  Learner l(toyConfig("naive-ga"), kToy, 2);
  env::ToyCrawlerEnv e;
  l.run(e, 2000);
  double best = -1e300;
  for (const is::Estimate& v : l.algorithmAs<MggGa>().memberEstimates())
    best = std::max(best, v.value);
  EXPECT_EQ(l.bestValue(), best);
}

TEST(NaiveGa, BeatsRandomSearchWithTheSameBudgetOnTheToyCrawler) {
  // the true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over seeds
  double learnt = 0.0, random = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    Learner l(toyConfig("naive-ga"), kToy, seed);
    env::ToyCrawlerEnv e;
    l.run(e, 40000);
    learnt += testing::trueValue(e, kToy, l.bestParameters(), 50, 20, 100 + seed) / 3;
    const Eigen::VectorXd r = testing::randomSearchBest(e, kToy, 40000, 20, 2.0, 200 + seed);
    random += testing::trueValue(e, kToy, r, 50, 20, 300 + seed) / 3;
  }
  std::printf("  toy crawler: random search %.3f, learnt %.3f (true values, mean of seeds)\n",
              random, learnt);
  EXPECT_GT(learnt, random) << "random search " << random << ", learnt " << learnt;
}

}  // namespace
}  // namespace crawler::learn
