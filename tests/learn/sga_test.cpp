#include "crawler/learn/sga.hpp"

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

TEST(Sga, OneIterationIsOneEpisode) {
  SgaLearner l(toyConfig(Method::Sga), kToy, 1);
  env::ToyCrawlerEnv e;
  const Eigen::VectorXd before = l.parameters();
  l.run(e, 1000, {}, 5);
  EXPECT_EQ(l.envSteps(), 5u * 20u);
  EXPECT_NE(l.parameters(), before);
  EXPECT_TRUE(l.parameters().allFinite());
}

TEST(Sga, StepSizeIsClipped) {
  LearnerConfig c = toyConfig(Method::Sga);
  c.sga.learning_rate = 1e6;  // absurd: every step is clipped to max_update_norm
  c.sga.max_update_norm = 0.01;
  SgaLearner l(c, kToy, 2);
  env::ToyCrawlerEnv e;
  const Eigen::VectorXd before = l.parameters();
  l.run(e, 1000, {}, 1);
  EXPECT_LE((l.parameters() - before).norm(), 20 * 0.01 + 1e-12);
}

TEST(Sga, ImprovesTheToyCrawlerFromARandomStart) {
  double gain = 0.0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    SgaLearner l(toyConfig(Method::Sga), kToy, seed);
    env::ToyCrawlerEnv e;
    l.run(e, 10000);
    gain += l.records().back().eval_mean - l.records().front().eval_mean;
  }
  EXPECT_GT(gain / 4, 0.06);
}

TEST(Sga, ClimbsTheTargetTask) {
  // one-state task: the gradient points at the target; SGA must get close
  env::TargetEnv e(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 0.9));
  LearnerConfig c = toyConfig(Method::Sga);
  SgaLearner l(c, {1, 1}, 3);
  l.run(e, 6000);
  EXPECT_GT(l.records().back().eval_mean, l.records().front().eval_mean);
  EXPECT_GT(l.records().back().eval_mean, 0.97);
}

}  // namespace
}  // namespace crawler::learn
