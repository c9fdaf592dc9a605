#include "crawler/policy/policy.hpp"

#include "crawler/policy/periodic_gaussian.hpp"

#include <stdexcept>

namespace crawler::policy {

double Policy::logProbEpisode(const core::Episode& episode) const {
  const int m = episode.length();
  if (episode.observations.cols() < m || episode.actions.cols() < m)
    throw std::invalid_argument(std::string(shape().policy_class->name()) +
                                ": episode does not match the policy's shape");
  return logProbSum(episode.observations, episode.actions, m);
}

double Policy::logProbSum(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::MatrixXd>& actions,
                          Eigen::Index steps) const {
  Eigen::VectorXd out(steps);
  stepLogProbs(observations, actions, out);
  return out.sum();
}

Eigen::VectorXd Policy::stepLogProbs(const core::Episode& episode) const {
  const int m = episode.length();
  if (episode.observations.rows() != shape().observation_size ||
      episode.actions.rows() != shape().action_size || episode.observations.cols() < m ||
      episode.actions.cols() < m)
    throw std::invalid_argument(std::string(shape().policy_class->name()) +
                                ": episode does not match the policy's shape");
  Eigen::VectorXd out(m);
  stepLogProbs(episode.observations.leftCols(m), episode.actions.leftCols(m), out);
  return out;
}

void Policy::stepLogProbs(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                          const Eigen::Ref<const Eigen::MatrixXd>& actions,
                          Eigen::Ref<Eigen::VectorXd> out) const {
  for (Eigen::Index t = 0; t < out.size(); ++t)
    out(t) = logProbAt(observations.col(t), static_cast<int>(t), actions.col(t));
}

namespace {

std::vector<const PolicyClass*>& registry() {
  static std::vector<const PolicyClass*> all = {&sigmoidGaussianClass(), &periodicGaussianClass(),
                                                &periodicGaussianFineClass()};
  return all;
}

}  // namespace

const std::vector<const PolicyClass*>& policyClasses() {
  return registry();
}

void registerPolicyClass(const PolicyClass& policy_class) {
  const std::string name = policy_class.name();
  if (name.empty()) throw std::invalid_argument("registerPolicyClass: a class needs a name");
  for (const PolicyClass* c : registry())
    if (name == c->name())
      throw std::invalid_argument("registerPolicyClass: a policy class '" + name +
                                  "' is already registered");
  registry().push_back(&policy_class);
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
