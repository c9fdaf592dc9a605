// GaussianPolicy: the paper's stochastic policy (4.2), generalised to S observation and J action
// dimensions. Features F = (x_1..x_S, 1-x_1..1-x_S, 1) (2S+1). For action dimension i:
//   mu_i    = sigmoid(sum_{k < 2S} theta(k, i) F_k)
//   sigma_i = sigmoid(theta(2S, i)) + 0.1
// and a_i is drawn from N(mu_i, sigma_i^2) truncated to [0, 1] (out-of-range draws resampled).
// theta is a (2S+1) x J matrix stored column-major in a vector of (2S+1)*J parameters: column i
// holds action dimension i. A policy is a value type; it shares nothing and is cheap to build.
#pragma once

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/core/random.hpp"

namespace crawler::policy {

struct PolicyShape {
  int observation_size = 0;  // S
  int action_size = 0;       // J
  int featureCount() const { return 2 * observation_size + 1; }
  int parameterCount() const { return featureCount() * action_size; }
  bool operator==(const PolicyShape& o) const {
    return observation_size == o.observation_size && action_size == o.action_size;
  }
};

class GaussianPolicy {
 public:
  static constexpr double kSigmaFloor = 0.1;  // sigma = sigmoid(.) + kSigmaFloor
  static constexpr int kMaxResampleTries = 64;

  // Throws std::invalid_argument when theta has the wrong size or non-finite entries.
  GaussianPolicy(PolicyShape shape, Eigen::VectorXd theta);

  const PolicyShape& shape() const { return shape_; }
  const Eigen::VectorXd& parameters() const { return theta_; }

  Eigen::VectorXd features(const Eigen::VectorXd& x) const;  // (2S+1)
  Eigen::VectorXd mean(const Eigen::VectorXd& x) const;      // mu (J)
  const Eigen::VectorXd& stddev() const { return sigma_; }   // sigma (J), state-independent

  // Draws an action in [0,1]^J; `fallbacks` (optional) counts dimensions that needed the
  // inverse-CDF fallback of sampleTruncNormal.
  Eigen::VectorXd sample(const Eigen::VectorXd& x, core::Rng& rng, int* fallbacks = nullptr) const;

  double logProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const;
  // d logProb / d theta (P), normaliser term included.
  Eigen::VectorXd gradLogProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const;

  // log Pr of the episode's actions given its observations: sum over steps (the action part of
  // log Pr(h | theta); the dynamics cancel in every importance ratio).
  double logProbEpisode(const core::Episode& episode) const;
  // Per-step terms of logProbEpisode (M).
  Eigen::VectorXd stepLogProbs(const core::Episode& episode) const;

 private:
  PolicyShape shape_;
  Eigen::VectorXd theta_;
  Eigen::MatrixXd w_mu_;   // first 2S rows of theta (2S x J)
  Eigen::VectorXd sigma_;  // (J)
};

double sigmoid(double v);

}  // namespace crawler::policy
