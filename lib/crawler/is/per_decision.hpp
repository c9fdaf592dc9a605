// Per-decision multi-policy (Shelton) importance sampling over a LikelihoodCache's pool.
//
// Episode i of the pool was drawn from the mixture of the N stored policies. The reward r_it of
// its step t depends only on the actions of steps 0..t, so its weight needs only that prefix:
//   w_it = prod_{k<=t} pi'(a_ik|x_ik) / sum_j prod_{k<=t} pi_j(a_ik|x_ik)
// and the value (mean reward per step) is the mean over t of the weighted estimate
// sum_i r_it w_it / sum_i w_it (is::perDecisionWeighted). Early rewards thus keep weights with
// few factors, whose variance grows with t instead of with M: the estimator meant to lift the
// paper's ~30-step limit on episode length.
//
// Building the object computes the step log-probabilities of every episode under every stored
// policy and the prefix mixture denominators: O(N^2 M) density evaluations, once per
// generation. Each estimate then costs O(N M) (the target's step log-probabilities).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "crawler/is/estimators.hpp"
#include "crawler/is/likelihood_cache.hpp"

namespace crawler::is {

class PerDecisionMixture {
 public:
  explicit PerDecisionMixture(const LikelihoodCache& pool);

  Estimate estimate(const Eigen::VectorXd& theta) const;  // any policy of the pool's shape
  Estimate member(int j) const;                           // stored policy j, no density work

  // log sum_j prod_{k<=t} pi_j(a_ik | x_ik) for episode i (its length).
  const Eigen::VectorXd& logPrefixMixture(int i) const { return log_den_.at(std::size_t(i)); }

 private:
  Estimate fromTargetSteps(const std::vector<Eigen::VectorXd>& target_step_logp) const;

  const LikelihoodCache& pool_;
  std::vector<std::vector<Eigen::VectorXd>> step_logp_;  // [i][j]: episode i under policy j
  std::vector<Eigen::VectorXd> log_den_;                 // [i]: prefix mixture denominators
  std::vector<Eigen::VectorXd> rewards_;                 // [i]
};

}  // namespace crawler::is
