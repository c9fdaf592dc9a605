#include "crawler/policy/policy.hpp"

#include <stdexcept>

namespace crawler::policy {

double Policy::logProbEpisode(const core::Episode& episode) const {
  return stepLogProbs(episode).sum();
}

Eigen::VectorXd Policy::stepLogProbs(const core::Episode& episode) const {
  const int m = episode.length();
  if (episode.observations.rows() != shape().observation_size ||
      episode.actions.rows() != shape().action_size || episode.observations.cols() < m ||
      episode.actions.cols() < m)
    throw std::invalid_argument(std::string(shape().policy_class->name()) +
                                ": episode does not match the policy's shape");
  Eigen::VectorXd out(m);
  for (int t = 0; t < m; ++t) out(t) = logProb(episode.observations.col(t), episode.actions.col(t));
  return out;
}

const std::vector<const PolicyClass*>& policyClasses() {
  static const std::vector<const PolicyClass*> all = {&sigmoidGaussianClass()};
  return all;
}

const PolicyClass& findPolicyClass(const std::string& name) {
  std::string list;
  for (const PolicyClass* c : policyClasses()) {
    if (name == c->name()) return *c;
    list += (list.empty() ? "" : ", ") + std::string(c->name());
  }
  throw std::invalid_argument("unknown policy kind '" + name + "' (expected " + list + ")");
}

}  // namespace crawler::policy
