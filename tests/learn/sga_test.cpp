#include "crawler/learn/methods/sga.hpp"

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
  // The true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over 8 seeds of 100,000 steps. At 10,000
  // steps SGA does not beat random search (the difference 0.020 per step, sd 0.093 per seed over
  // seeds 0-19: a seed either finds a 0.3 cycle or stays near 0). Measured at 100,000 over seeds
  // 0-39: learnt 0.247 (sd 0.130), random search 0.067 (0.029), the difference 0.180 (0.129);
  // over seeds 0-7 0.150. The margin, 0.05 per step (10 % of the optimum 0.5), is what a mean of
  // 8 seeds fell below in 0.3 % of bootstrap draws (with fewer than 2 of 8 seeds learning).
  const auto [learnt, random] = testing::learntAndRandomOnToy(toyConfig("sga"), kToy, 100000, 8);
  EXPECT_GE(learnt - random, 0.05) << "random search " << random << ", learnt " << learnt;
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
