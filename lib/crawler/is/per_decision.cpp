#include "crawler/is/per_decision.hpp"

#include <stdexcept>

namespace crawler::is {

PerDecisionMixture::PerDecisionMixture(const LikelihoodCache& pool) : pool_(pool) {
  const int n = pool.size();
  step_logp_.resize(std::size_t(n));
  log_den_.resize(std::size_t(n));
  rewards_.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    const core::Episode& ep = pool.episode(i);
    auto& rows = step_logp_[std::size_t(i)];
    rows.reserve(std::size_t(n));
    for (int j = 0; j < n; ++j) rows.push_back(pool.policy(j).stepLogProbs(ep));
    // Denominators: log sum_j exp(prefix sum of row j), step by step.
    const Eigen::Index m = ep.rewards.size();
    Eigen::VectorXd acc = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd den(m);
    for (Eigen::Index t = 0; t < m; ++t) {
      for (int j = 0; j < n; ++j) acc(j) += rows[std::size_t(j)](t);
      den(t) = logSumExp(acc);
    }
    log_den_[std::size_t(i)] = std::move(den);
    rewards_[std::size_t(i)] = ep.rewards;
  }
}

Estimate PerDecisionMixture::fromTargetSteps(
    const std::vector<Eigen::VectorXd>& target_step_logp) const {
  std::vector<Eigen::VectorXd> prefix(target_step_logp.size());
  for (std::size_t i = 0; i < target_step_logp.size(); ++i) {
    const Eigen::VectorXd& s = target_step_logp[i];
    if (s.size() != log_den_[i].size())
      throw std::invalid_argument("PerDecisionMixture: episode length mismatch");
    Eigen::VectorXd p(s.size());
    double acc = 0.0;
    for (Eigen::Index t = 0; t < s.size(); ++t) {
      acc += s(t);
      p(t) = acc - log_den_[i](t);
    }
    prefix[i] = std::move(p);
  }
  return perDecisionWeighted(prefix, rewards_);
}

Estimate PerDecisionMixture::estimate(const Eigen::VectorXd& theta) const {
  const std::unique_ptr<policy::Policy> target = pool_.shape().make(theta);
  std::vector<Eigen::VectorXd> steps;
  steps.reserve(std::size_t(pool_.size()));
  for (int i = 0; i < pool_.size(); ++i) steps.push_back(target->stepLogProbs(pool_.episode(i)));
  return fromTargetSteps(steps);
}

Estimate PerDecisionMixture::member(int j) const {
  if (j < 0 || j >= pool_.size()) throw std::out_of_range("PerDecisionMixture::member");
  std::vector<Eigen::VectorXd> steps;
  steps.reserve(step_logp_.size());
  for (const auto& rows : step_logp_) steps.push_back(rows[std::size_t(j)]);
  return fromTargetSteps(steps);
}

}  // namespace crawler::is
