// Episode: one run of a policy in an Env, as stored experience. Nothing of Bullet.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace crawler::core {

struct Episode {
  Eigen::MatrixXd observations;  // observation before each decision (S x M)
  Eigen::MatrixXd actions;       // action taken (J x M)
  Eigen::VectorXd rewards;       // reward of each step (M)
  bool faulted = false;          // ended early by a physics fault
  bool fell = false;             // ended early by the fall rule (env/episode.hpp)
  int length() const { return static_cast<int>(rewards.size()); }
  double totalReward() const { return rewards.sum(); }
  // The paper's value of an episode: average reward per step (2.1).
  double meanReward() const { return length() > 0 ? rewards.mean() : 0.0; }
};

}  // namespace crawler::core
