// NaiveGaLearner: the paper's naive GA (2.2, Figure 1; naive-GA-1 with M = 20, naive-GA-2 with
// M = 600). Same UNDX + MGG as GA-IS, but every child is valued by running its own M-step
// episode (its mean reward per step), so a generation charges C*M env steps. Parents keep the
// value of the episode they were valued by. Iteration 0 values the N random initial policies.
#pragma once

#include <vector>

#include "crawler/learn/learner.hpp"

namespace crawler::learn {

class NaiveGaLearner : public Learner {
 public:
  NaiveGaLearner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed);

  const std::vector<Eigen::VectorXd>& population() const { return population_; }
  const std::vector<double>& values() const { return values_; }  // NaN before iteration 0

  Eigen::VectorXd bestParameters() const override;
  double bestValue() const override;
  std::uint64_t nextIterationSteps() const override;

 protected:
  void iterate(env::Env& env) override;
  Diagnostics diagnostics() const override;
  void saveState(BinaryWriter& w) const override;
  void loadState(BinaryReader& r) override;

 private:
  int bestIndex() const;
  std::vector<Eigen::VectorXd> population_;
  std::vector<double> values_;
  bool initialised_ = false;
};

}  // namespace crawler::learn
