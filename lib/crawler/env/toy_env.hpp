// Tiny analytic environments for testing the learning modules in milliseconds, without Bullet.
//
// TargetEnv: the observation never changes (x0); the reward of action a is
//   r(a) = 1 - (1/J) sum_i (a_i - c_i)^2,
// so the true value of any policy with per-dimension action mean m_i and variance v_i at x0 is
//   V = 1 - (1/J) sum_i (v_i + (m_i - c_i)^2)     (expectedReward below)
// for every episode length: the steps are independent and identically distributed.
//
// ToyCrawlerEnv: a two-joint caricature of the paper's crawling robot (S = J = 2). The state is
// the previous action (the arm reached its target): x = (swing, lift), lift near 1 = the arm on
// the ground. The reward of action a from state x is
//   r = (x_1 - a_1) * (x_2 + a_2 - 1)
// i.e. swinging the arm backwards while it stays down pushes the body forward, and swinging it
// forwards while it stays up also scores (the body coasts); swinging while the lift changes
// scores little. The gait (0,0) -> (1,0) -> (1,1) -> (0,1) -> (0,0) earns 0.5 per step, the best
// of all cycles of up to 4 steps on a 5x5 grid; a uniformly random policy earns 0. Its optimum
// needs a state-dependent policy.
// Resets start from a state drawn uniformly from the reset seed.
#pragma once

#include <cstdint>

#include "crawler/env/env.hpp"

namespace crawler::env {

class TargetEnv : public Env {
 public:
  // x0 (S) in [0,1]^S, target c (J) in [0,1]^J.
  TargetEnv(Eigen::VectorXd x0, Eigen::VectorXd target);
  const Spaces& spaces() const override { return spaces_; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  StepResult step(const Eigen::VectorXd& action) override;
  std::uint64_t totalSteps() const override { return steps_; }
  std::uint64_t totalSubsteps() const override { return steps_; }
  std::string describe() const override;

  double reward(const Eigen::VectorXd& action) const;
  // True expected reward per step of a policy whose action at x0 has per-dimension mean m and
  // variance v.
  double expectedReward(const Eigen::VectorXd& mean, const Eigen::VectorXd& variance) const;
  const Eigen::VectorXd& x0() const { return x0_; }
  const Eigen::VectorXd& target() const { return target_; }

 private:
  Eigen::VectorXd x0_, target_;
  Spaces spaces_;
  std::uint64_t steps_ = 0;
};

class ToyCrawlerEnv : public Env {
 public:
  ToyCrawlerEnv();
  const Spaces& spaces() const override { return spaces_; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  StepResult step(const Eigen::VectorXd& action) override;
  std::uint64_t totalSteps() const override { return steps_; }
  std::uint64_t totalSubsteps() const override { return steps_; }
  std::string describe() const override;

 private:
  Spaces spaces_;
  Eigen::VectorXd state_;
  std::uint64_t steps_ = 0;
};

}  // namespace crawler::env
