// PeriodicGaussianPolicy: a gait-shaped stochastic policy (class "periodic-gaussian", issue 24).
// Legged-robot practice learns gaits in a space shaped like a gait: per joint a periodic target
// on a shared frequency, with sensor feedback. Here, for action dimension i at decision t of an
// episode (0 at reset), with touch bits x_{J..S-1} (the env's observation is J joint positions,
// then T = S - J touch bits):
//   u_i(t, x) = b_i + a1_i sin(w t) + c1_i cos(w t) + a2_i sin(2 w t) + c2_i cos(2 w t)
//               + sum_k f_ik x_{J+k}                              (touch feedback, T weights)
//   mu_i      = sigmoid(u_i),   sigma_i = sigmoid(s_i) + 0.1       (as the paper's class)
//   w         = pi sigmoid(theta_w)    (radians per decision, in (0, pi): at most half a cycle a
//                                       step; theta_w = 0 gives w = pi/2, a 4-decision cycle)
// and a_i ~ N(mu_i, sigma_i^2) truncated to [0, 1], as the sigmoid-Gaussian's. Two harmonics
// give any 4-keyframe cycle per joint (4 values: b, a1, c1, c2 at w = pi/2). The log-likelihood
// of an episode is exact (the phase is a function of t alone, so pi(a_t | x_t, t) is a product
// of truncated normals), so GA-IS, its archive and the per-decision estimator use it unchanged.
// Parameters: (6 + T) per joint plus one shared, P = (6 + T) J + 1, linear in J whatever S
// (the sigmoid-Gaussian's (2S+1) J grows with S x J: 528 against 97 for a 16-joint quadruped).
// Layout: theta = [block_0 .. block_{J-1}, theta_w], block_i = (b, a1, c1, a2, c2, s, f_i1..f_iT).
//
// Two classes share this form and differ only in the noise: "periodic-gaussian" (sigma_i =
// sigmoid(s_i) + 0.1, the paper's range) and "periodic-gaussian-fine" (sigma_i = 0.03 + 0.05
// sigmoid(s_i), in (0.03, 0.08)). Under the floor of 0.1 an exact walking gait is worth a quarter
// of itself (quadruped12's upright keyframe gait: 3.01 cm/step exact, 0.72 with sigma = 0.1 on
// its targets), hardly more than a noisy shuffle, so the sampled value a learner climbs barely
// tells a gait from a shuffle. A lower floor alone is not enough: with sigma in (0.03, 1.03),
// GA-IS left half of quadruped12's joints at sigma near 1 (near-uniform actions), so the mean
// action was another policy than the one valued (README, "A box and less noise"). The fine
// class caps the noise too, so its mean action is the policy it learned, give or take 0.08.
#pragma once

#include <Eigen/Core>

#include "crawler/core/random.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::policy {

class PeriodicGaussianPolicy : public Policy {
 public:
  static constexpr double kSigmaFloor = 0.1;       // periodic-gaussian
  static constexpr double kFineSigmaFloor = 0.03;  // periodic-gaussian-fine: sigma in
  static constexpr double kFineSigmaSpan = 0.05;   //   (floor, floor + span)
  static constexpr int kMaxResampleTries = 64;
  static constexpr int kTermsPerJoint = 6;  // b, a1, c1, a2, c2, s

  // Throws std::invalid_argument when theta has the wrong size or non-finite entries, or when
  // S < J (the observation must hold the J joint positions first).
  PeriodicGaussianPolicy(PolicyShape shape, Eigen::VectorXd theta);

  static int parameterCount(int observation_size, int action_size) {
    return (kTermsPerJoint + (observation_size - action_size)) * action_size + 1;
  }

  const PolicyShape& shape() const override { return shape_; }
  const Eigen::VectorXd& parameters() const override { return theta_; }
  double frequency() const { return omega_; }  // w [rad per decision]
  const Eigen::VectorXd& stddev() const { return sigma_; }
  double sigmaFloor() const { return floor_; }

  Eigen::VectorXd meanAt(const Eigen::VectorXd& x, int t) const override;
  Eigen::VectorXd sampleAt(const Eigen::VectorXd& x, int t, core::Rng& rng) const override;
  double logProbAt(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a) const override;
  Eigen::VectorXd gradLogProbAt(const Eigen::VectorXd& x, int t,
                                const Eigen::VectorXd& a) const override;

  // Without t the action is undefined: these throw std::logic_error.
  Eigen::VectorXd sample(const Eigen::VectorXd& x, core::Rng& rng) const override;
  Eigen::VectorXd mean(const Eigen::VectorXd& x) const override;
  double logProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const override;
  Eigen::VectorXd gradLogProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const override;

 private:
  int block() const { return kTermsPerJoint + touch_; }
  struct Harmonics {
    double s1, c1, s2, c2;  // sin(wt), cos(wt), sin(2wt), cos(2wt)
  };
  Harmonics harmonics(int t) const;
  double argument(const Eigen::VectorXd& x, const Harmonics& h, int i) const;  // u_i(t, x)
  PolicyShape shape_;
  Eigen::VectorXd theta_;
  int touch_ = 0;  // T
  double omega_ = 0.0;
  double floor_ = kSigmaFloor;
  double span_ = 1.0;  // sigma_i = floor_ + span_ sigmoid(s_i)
  Eigen::VectorXd sigma_;
};

const PolicyClass& periodicGaussianClass();
const PolicyClass& periodicGaussianFineClass();
// Whether the class is one of the two above.
bool isPeriodicGaussian(const PolicyClass& policy_class);

}  // namespace crawler::policy
