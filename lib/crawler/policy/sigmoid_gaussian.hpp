// SigmoidGaussianPolicy: the paper's stochastic policy (4.2), generalised to S observation and
// J action dimensions, the shipped implementation of policy::Policy (class "sigmoid-gaussian").
// Features F = (x_1..x_S, 1-x_1..1-x_S) (2S). For action dimension i:
//   mu_i    = sigmoid(sum_k w(k, i) F_k)           mean weights w: 2S x J
//   sigma_i = sigmoid(s_i) + 0.1                   sigma parameters s: J, apart from the features
// and a_i is drawn from N(mu_i, sigma_i^2) truncated to [0, 1] (out-of-range draws resampled).
// Parameter layout (kept from the first version, so stored policies and results stay valid):
// theta is a (2S+1) x J matrix stored column-major, column i = action dimension i: its first 2S
// rows are w(., i), its last row s_i (meanWeightIndex, sigmaIndex). A policy is a value type;
// it shares nothing and is cheap to build.
#pragma once

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/core/random.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::policy {

class SigmoidGaussianPolicy : public Policy {
 public:
  static constexpr double kSigmaFloor = 0.1;  // sigma = sigmoid(.) + kSigmaFloor
  static constexpr int kMaxResampleTries = 64;

  // Throws std::invalid_argument when theta has the wrong size or non-finite entries.
  SigmoidGaussianPolicy(PolicyShape shape, Eigen::VectorXd theta);

  // (2S+1) J parameters; where w(k, i) and s_i sit in theta.
  static int parameterCount(int observation_size, int action_size) {
    return (2 * observation_size + 1) * action_size;
  }
  static int meanWeightIndex(int observation_size, int k, int i) {
    return i * (2 * observation_size + 1) + k;
  }
  static int sigmaIndex(int observation_size, int i) {
    return i * (2 * observation_size + 1) + 2 * observation_size;
  }

  const PolicyShape& shape() const override { return shape_; }
  const Eigen::VectorXd& parameters() const override { return theta_; }

  Eigen::VectorXd features(const Eigen::VectorXd& x) const;       // (x, 1-x, 1): 2S+1
  Eigen::VectorXd mean(const Eigen::VectorXd& x) const override;  // mu (J)
  const Eigen::VectorXd& stddev() const { return sigma_; }        // sigma (J), state-independent

  Eigen::VectorXd sample(const Eigen::VectorXd& x, core::Rng& rng) const override {
    return sample(x, rng, nullptr);
  }
  // The same; `fallbacks` (may be null) counts dimensions that needed the inverse-CDF fallback
  // of sampleTruncNormal.
  Eigen::VectorXd sample(const Eigen::VectorXd& x, core::Rng& rng, int* fallbacks) const;

  double logProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const override;
  // d logProb / d theta (P), normaliser term included.
  Eigen::VectorXd gradLogProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const override;
  // All steps at once, in scalar loops of a fixed order (a step's bits do not depend on how many
  // are evaluated together), the normaliser from truncMassInside. logProb is this on one
  // column, so both give the same bits.
  using Policy::stepLogProbs;
  void stepLogProbs(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                    const Eigen::Ref<const Eigen::MatrixXd>& actions,
                    Eigen::Ref<Eigen::VectorXd> out) const override;
  // The same summed without a logarithm per step: the normalisers' factors 1 - (mass outside
  // [0, 1]) are multiplied (folded into the sum before they could underflow) and logged once.
  double logProbSum(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                    const Eigen::Ref<const Eigen::MatrixXd>& actions,
                    Eigen::Index steps) const override;

 private:
  PolicyShape shape_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd w_mu_;   // first 2S rows of theta (2S x J)
  Eigen::VectorXd sigma_;  // (J)
  // the mean's argument as w_x . x + b: w_x = w(0:S) - w(S:2S) (S x J), b = sum of w(S:2S)
  Eigen::MatrixXd w_x_;
  Eigen::VectorXd bias_;
  Eigen::VectorXd log_sigma_norm_;  // log sigma_i + log sqrt(2 pi)
  Eigen::VectorXd inv_sigma_;       // 1 / sigma_i
  template <class Step>
  void forEachStep(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::MatrixXd>& actions, Eigen::Index steps,
                   Step&& step) const;
};

double sigmoid(double v);

}  // namespace crawler::policy
