// Importance-sampling estimators of a target policy's value from episodes of other policies,
// all computed from log weights (log-sum-exp), so episodes of 200+ steps, whose probability
// products underflow doubles, stay finite. Every estimate carries its effective sample size
// ESS = (sum w)^2 / sum w^2 (1 <= ESS <= N; N when all weights are equal).
//
// Notation: R_i the return (value) of episode i, log_w_i = log of its importance weight.
//   ordinary:  V = (1/N) sum_i R_i w_i                         (unbiased)
//   weighted:  V = sum_i R_i w_i / sum_i w_i                   (Precup; biased, consistent)
//   Shelton:   w_i = Pr(h_i|theta') / sum_j Pr(h_i|theta_j), then weighted
//   per-decision: reward r_t of episode i weighted by the ratio of steps 1..t only.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace crawler::is {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double ess = 0.0;  // effective sample size of the weights used
  int samples = 0;   // N
};

// log(sum exp(v)); -inf for an empty vector or all -inf entries.
double logSumExp(const Eigen::Ref<const Eigen::VectorXd>& v);

// ESS from log weights; 0 when every weight is 0.
double effectiveSampleSize(const Eigen::Ref<const Eigen::VectorXd>& log_w);

Estimate ordinaryIs(const Eigen::VectorXd& log_w, const Eigen::VectorXd& returns);
Estimate weightedIs(const Eigen::VectorXd& log_w, const Eigen::VectorXd& returns);

// Weighted IS with tempered weights w_i^alpha (adaptive tempering, as sequential Monte Carlo
// samplers temper their likelihoods): alpha is the largest in [0, 1] whose weights reach
// ESS >= min(ess_target, number of non-zero weights), found by bisection (50 halvings), and 1
// when the plain weights already do (then the result is weightedIs's, bit for bit). alpha = 0
// gives every episode with a non-zero weight the same weight: their plain mean. Tempering
// trades bias (toward the mean of the nearby episodes) for variance: in high dimension the
// plain weights fall on one episode (ESS 1), and a child is then valued by that one episode's
// noisy return. ess_target <= 0: off. Estimate::ess is the tempered weights' ESS.
Estimate temperedWeightedIs(const Eigen::VectorXd& log_w, const Eigen::VectorXd& returns,
                            double ess_target, double* alpha_out = nullptr);

// log_target(i) = log Pr(h_i | theta'); log_mixture(i) = log sum_j Pr(h_i | theta_j).
// ess_target > 0: the weights tempered to reach that ESS (temperedWeightedIs).
Estimate sheltonIs(const Eigen::VectorXd& log_target, const Eigen::VectorXd& log_mixture,
                   const Eigen::VectorXd& returns, double ess_target = 0.0);

// Per-decision estimators of the value "mean reward per step". For episode i (length M_i),
// log_ratio_prefix[i](t) = log of the importance ratio of its steps 0..t, rewards[i](t) = r_t.
//   ordinary:  V = (1/N) sum_i (1/M_i) sum_t r_it w_it
//   weighted:  V = mean over t of [sum_i r_it w_it / sum_i w_it]  (over episodes with M_i > t)
// The ESS reported is the mean over t of the ESS of the step-t weights.
Estimate perDecisionOrdinary(const std::vector<Eigen::VectorXd>& log_ratio_prefix,
                             const std::vector<Eigen::VectorXd>& rewards);
Estimate perDecisionWeighted(const std::vector<Eigen::VectorXd>& log_ratio_prefix,
                             const std::vector<Eigen::VectorXd>& rewards);

// Prefix log ratios for one behaviour policy: cumulative sums of target - behaviour step terms.
Eigen::VectorXd prefixLogRatios(const Eigen::VectorXd& target_step_logp,
                                const Eigen::VectorXd& behaviour_step_logp);
// Prefix log ratios against the mixture of N behaviour policies (Shelton, per decision):
// behaviour_step_logp[j] = step log-probs of this episode under policy j; the denominator at t
// is log sum_j prod_{k<=t} pi_j.
Eigen::VectorXd mixturePrefixLogRatios(const Eigen::VectorXd& target_step_logp,
                                       const std::vector<Eigen::VectorXd>& behaviour_step_logp);

}  // namespace crawler::is
