// The naive GA: MggGa with the episode valuation.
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
  // The true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over 6 seeds of 40,000 steps. Measured over
  // seeds 0-39: learnt 0.254 per step (sd 0.093 per seed), random search 0.058 (0.026), the
  // difference 0.197 (0.094); over seeds 0-5 0.205. The margin, 0.08 per step (16 % of the
  // optimum 0.5), is what a mean of 6 seeds fell below in 0.3 % of bootstrap draws.
  const auto [learnt, random] =
      testing::learntAndRandomOnToy(toyConfig("naive-ga"), kToy, 40000, 6);
  EXPECT_GE(learnt - random, 0.08) << "random search " << random << ", learnt " << learnt;
}

}  // namespace
}  // namespace crawler::learn
