// SgaLearner: Kimura's stochastic gradient ascent (the paper's SGA baseline, [2]) with an
// eligibility trace and a running reward baseline, updating at every step (see SgaConfig for
// the update and its parameters). One iteration is one episode of sga.episode_steps steps; the
// trace is reset at each episode start. The learner's own value is the running baseline b, and
// its best policy is the current one.
#pragma once

#include "crawler/learn/learner.hpp"

namespace crawler::learn {

class SgaLearner : public Learner {
 public:
  SgaLearner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed);

  const Eigen::VectorXd& parameters() const { return theta_; }
  double baseline() const { return baseline_; }

  Eigen::VectorXd bestParameters() const override { return theta_; }
  double bestValue() const override;
  std::uint64_t nextIterationSteps() const override { return firstIterationSteps(config()); }

 protected:
  void iterate(env::Env& env) override;
  Diagnostics diagnostics() const override { return {}; }
  void saveState(BinaryWriter& w) const override;
  void loadState(BinaryReader& r) override;

 private:
  Eigen::VectorXd theta_;
  double baseline_ = 0.0;
  bool has_baseline_ = false;
};

}  // namespace crawler::learn
