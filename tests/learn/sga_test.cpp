#include "crawler/learn/methods/sga.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/learner.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

TEST(Sga, OneIterationIsOneEpisode) {
  Learner l(toyConfig("sga"), kToy, 1);
  env::ToyCrawlerEnv e;
  const Eigen::VectorXd before = l.algorithmAs<Sga>().parameters();
  l.run(e, 1000, {}, 5);
  EXPECT_EQ(l.envSteps(), 5u * 20u);
  EXPECT_NE(l.algorithmAs<Sga>().parameters(), before);
  EXPECT_TRUE(l.algorithmAs<Sga>().parameters().allFinite());
}

TEST(Sga, StepSizeIsClipped) {
  LearnerConfig c = toyConfig("sga");
  c.set("sga_rate", 1e6);  // absurd: every step is clipped to max_update_norm
  c.set("sga_max_update_norm", 0.01);
  Learner l(c, kToy, 2);
  env::ToyCrawlerEnv e;
  const Eigen::VectorXd before = l.algorithmAs<Sga>().parameters();
  l.run(e, 1000, {}, 1);
  EXPECT_LE((l.algorithmAs<Sga>().parameters() - before).norm(), 20 * 0.01 + 1e-12);
}

TEST(Sga, BeatsRandomSearchWithTheSameBudgetOnTheToyCrawler) {
  // the true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over seeds
  double learnt = 0.0, random = 0.0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    Learner l(toyConfig("sga"), kToy, seed);
    env::ToyCrawlerEnv e;
    l.run(e, 10000);
    learnt += testing::trueValue(e, kToy, l.bestParameters(), 50, 20, 100 + seed) / 4;
    const Eigen::VectorXd r = testing::randomSearchBest(e, kToy, 10000, 20, 2.0, 200 + seed);
    random += testing::trueValue(e, kToy, r, 50, 20, 300 + seed) / 4;
  }
  std::printf("  toy crawler: random search %.3f, learnt %.3f (true values, mean of seeds)\n",
              random, learnt);
  EXPECT_GT(learnt, random) << "random search " << random << ", learnt " << learnt;
}

TEST(Sga, ClimbsTheTargetTask) {
  // one-state task: the gradient points at the target; SGA must get close
  env::TargetEnv e(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 0.9));
  LearnerConfig c = toyConfig("sga");
  Learner l(c, {1, 1}, 3);
  l.run(e, 6000);
  EXPECT_GT(l.records().back().eval_mean, l.records().front().eval_mean);
  EXPECT_GT(l.records().back().eval_mean, 0.97);
}

}  // namespace
}  // namespace crawler::learn
