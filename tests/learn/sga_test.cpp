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
  // the true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over seeds
  const auto [learnt, random] = testing::learntAndRandomOnToy(toyConfig("sga"), kToy, 10000, 4);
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
