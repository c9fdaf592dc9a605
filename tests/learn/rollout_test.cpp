#include "crawler/learn/rollout.hpp"

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::learn {
namespace {

// Faults on its third step.
class FaultyEnv : public env::ToyCrawlerEnv {
 public:
  env::StepResult step(const Eigen::VectorXd& a) override {
    env::StepResult r = ToyCrawlerEnv::step(a);
    if (++n_ == 3) {
      r.end = env::StepEnd::Fault;
      r.reward = 0.0;
    }
    return r;
  }

 private:
  int n_ = 0;
};

TEST(Rollout, RecordsObservationsActionsRewards) {
  env::ToyCrawlerEnv e;
  const policy::SigmoidGaussianPolicy p({2, 2}, Eigen::VectorXd::Zero(10));
  core::Rng rng(3);
  const core::Episode ep = runEpisode(e, p, 20, 99, rng);
  ASSERT_EQ(ep.length(), 20);
  EXPECT_EQ(ep.observations.cols(), 20);
  EXPECT_EQ(ep.actions.rows(), 2);
  EXPECT_FALSE(ep.faulted);
  // the state of the toy crawler is the previous action
  for (int t = 1; t < 20; ++t) EXPECT_EQ(ep.observations.col(t), ep.actions.col(t - 1));
  core::Rng rng2(3);
  const core::Episode again = runEpisode(e, p, 20, 99, rng2);
  EXPECT_EQ(again.actions, ep.actions);
  EXPECT_EQ(again.rewards, ep.rewards);
}

TEST(Rollout, FaultEndsTheEpisodeEarly) {
  FaultyEnv e;
  const policy::SigmoidGaussianPolicy p({2, 2}, Eigen::VectorXd::Zero(10));
  core::Rng rng(4);
  const core::Episode ep = runEpisode(e, p, 20, 1, rng);
  EXPECT_TRUE(ep.faulted);
  EXPECT_EQ(ep.length(), 3);
  EXPECT_EQ(ep.actions.cols(), 3);
}

TEST(Rollout, ShapeMismatchIsAnError) {
  env::ToyCrawlerEnv e;
  const policy::SigmoidGaussianPolicy p({3, 2}, Eigen::VectorXd::Zero(14));
  core::Rng rng(5);
  EXPECT_THROW(runEpisode(e, p, 5, 1, rng), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::learn
