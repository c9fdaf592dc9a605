// Tests of lib/crawler/env/toy_env.hpp (kept with the learn tests: the toy envs exist for them).
#include "crawler/env/toy_env.hpp"

#include <gtest/gtest.h>

#include "crawler/core/random.hpp"

namespace crawler::env {
namespace {

TEST(ToyEnv, TargetRewardAndExpectedReward) {
  TargetEnv e(Eigen::VectorXd::Constant(2, 0.3), Eigen::Vector2d(0.8, 0.1));
  EXPECT_EQ(e.reset(5), Eigen::VectorXd::Constant(2, 0.3));
  EXPECT_DOUBLE_EQ(e.step(Eigen::Vector2d(0.8, 0.1)).reward, 1.0);
  EXPECT_DOUBLE_EQ(e.step(Eigen::Vector2d(0.0, 0.1)).reward, 1.0 - 0.64 / 2);
  // Monte Carlo of uniform actions: mean 0.5, variance 1/12 per dimension
  core::Rng rng(1);
  double s = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i)
    s += e.reward(Eigen::Vector2d(core::uniform01(rng), core::uniform01(rng)));
  const double truth =
      e.expectedReward(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d::Constant(1.0 / 12));
  EXPECT_NEAR(s / n, truth, 0.002);
  EXPECT_EQ(e.totalSteps(), 2u);
  EXPECT_THROW(TargetEnv(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

TEST(ToyEnv, CrawlerGaitEarnsHalfPerStep) {
  ToyCrawlerEnv e;
  e.reset(0);
  // walk into the cycle, then measure it
  e.step(Eigen::Vector2d(0, 0));
  const Eigen::Vector2d cycle[] = {{1, 0}, {1, 1}, {0, 1}, {0, 0}};
  double s = 0.0;
  for (int k = 0; k < 4; ++k) s += e.step(cycle[k]).reward;
  EXPECT_DOUBLE_EQ(s / 4, 0.5);
}

TEST(ToyEnv, CrawlerResetIsAFunctionOfTheSeed) {
  ToyCrawlerEnv a, b;
  EXPECT_EQ(a.reset(7), b.reset(7));
  EXPECT_NE(a.reset(7), a.reset(8));
  EXPECT_TRUE(a.spaces().observation.contains(a.reset(123)));
}

}  // namespace
}  // namespace crawler::env
