#include "crawler/policy/sigmoid_gaussian.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "crawler/policy/truncated_normal.hpp"

namespace crawler::policy {

double sigmoid(double v) {
  if (v >= 0.0) return 1.0 / (1.0 + std::exp(-v));
  const double e = std::exp(v);
  return e / (1.0 + e);
}

SigmoidGaussianPolicy::SigmoidGaussianPolicy(PolicyShape shape, Eigen::VectorXd theta)
    : shape_(shape), theta_(std::move(theta)) {
  if (shape_.observation_size < 1 || shape_.action_size < 1)
    throw std::invalid_argument("SigmoidGaussianPolicy: shape needs S >= 1 and J >= 1");
  if (shape_.policy_class != &sigmoidGaussianClass())
    throw std::invalid_argument(std::string("SigmoidGaussianPolicy: the shape is of class ") +
                                shape_.policy_class->name());
  if (theta_.size() != shape_.parameterCount())
    throw std::invalid_argument("SigmoidGaussianPolicy: theta has " +
                                std::to_string(theta_.size()) + " parameters, shape needs " +
                                std::to_string(shape_.parameterCount()));
  if (!theta_.allFinite())
    throw std::invalid_argument("SigmoidGaussianPolicy: theta is not finite");
  const int f = 2 * shape_.observation_size + 1;
  const Eigen::Map<const Eigen::MatrixXd> th(theta_.data(), f, shape_.action_size);
  w_mu_ = th.topRows(f - 1);
  sigma_.resize(shape_.action_size);
  for (int i = 0; i < shape_.action_size; ++i) sigma_(i) = sigmoid(th(f - 1, i)) + kSigmaFloor;
}

Eigen::VectorXd SigmoidGaussianPolicy::features(const Eigen::VectorXd& x) const {
  const int s = shape_.observation_size;
  Eigen::VectorXd f(2 * s + 1);
  f.head(s) = x;
  f.segment(s, s) = Eigen::VectorXd::Ones(s) - x;
  f(2 * s) = 1.0;
  return f;
}

Eigen::VectorXd SigmoidGaussianPolicy::mean(const Eigen::VectorXd& x) const {
  const int s = shape_.observation_size;
  Eigen::VectorXd f(2 * s);
  f.head(s) = x;
  f.tail(s) = Eigen::VectorXd::Ones(s) - x;
  Eigen::VectorXd u = w_mu_.transpose() * f;
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = sigmoid(u(i));
  return u;
}

Eigen::VectorXd SigmoidGaussianPolicy::sample(const Eigen::VectorXd& x, core::Rng& rng,
                                              int* fallbacks) const {
  const Eigen::VectorXd mu = mean(x);
  Eigen::VectorXd a(shape_.action_size);
  for (int i = 0; i < shape_.action_size; ++i) {
    bool fb = false;
    a(i) = sampleTruncNormal(mu(i), sigma_(i), rng, kMaxResampleTries, &fb);
    if (fb && fallbacks) ++*fallbacks;
  }
  return a;
}

double SigmoidGaussianPolicy::logProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const {
  const Eigen::VectorXd mu = mean(x);
  double lp = 0.0;
  for (int i = 0; i < shape_.action_size; ++i) lp += truncLogDensity(a(i), mu(i), sigma_(i));
  return lp;
}

Eigen::VectorXd SigmoidGaussianPolicy::gradLogProb(const Eigen::VectorXd& x,
                                                   const Eigen::VectorXd& a) const {
  const int f = 2 * shape_.observation_size + 1;
  const Eigen::VectorXd feat = features(x);
  const Eigen::VectorXd mu = mean(x);
  Eigen::VectorXd g(shape_.parameterCount());
  for (int i = 0; i < shape_.action_size; ++i) {
    const LogNormaliserGrad d = truncLogDensityGrad(a(i), mu(i), sigma_(i));
    const double dmu_du = mu(i) * (1.0 - mu(i));
    const double s = sigma_(i) - kSigmaFloor;
    g.segment(i * f, f - 1) = (d.d_mu * dmu_du) * feat.head(f - 1);
    g(i * f + f - 1) = d.d_sigma * s * (1.0 - s);
  }
  return g;
}

Eigen::VectorXd SigmoidGaussianPolicy::stepLogProbs(const core::Episode& episode) const {
  const int m = episode.length();
  const int s = shape_.observation_size;
  if (episode.observations.rows() != s || episode.actions.rows() != shape_.action_size ||
      episode.observations.cols() < m || episode.actions.cols() < m)
    throw std::invalid_argument("SigmoidGaussianPolicy: episode does not match the policy's shape");
  Eigen::MatrixXd feat(2 * s, m);
  feat.topRows(s) = episode.observations.leftCols(m);
  feat.bottomRows(s) = (1.0 - episode.observations.leftCols(m).array()).matrix();
  const Eigen::MatrixXd u = w_mu_.transpose() * feat;  // J x M
  Eigen::VectorXd out(m);
  for (int t = 0; t < m; ++t) {
    double lp = 0.0;
    for (int i = 0; i < shape_.action_size; ++i)
      lp += truncLogDensity(episode.actions(i, t), sigmoid(u(i, t)), sigma_(i));
    out(t) = lp;
  }
  return out;
}

namespace {

class SigmoidGaussianClass : public PolicyClass {
 public:
  const char* name() const override { return "sigmoid-gaussian"; }
  const char* description() const override {
    return "features (x, 1-x); theta is (2S+1) x J column-major, column i = action i; mu_i = "
           "sigmoid(theta[0:2S, i] . (x, 1-x)), sigma_i = sigmoid(theta[2S, i]) + 0.1; actions "
           "N(mu, sigma^2) truncated to [0,1]";
  }
  int parameterCount(int observation_size, int action_size) const override {
    return SigmoidGaussianPolicy::parameterCount(observation_size, action_size);
  }
  std::unique_ptr<Policy> make(const PolicyShape& shape, Eigen::VectorXd theta) const override {
    return std::make_unique<SigmoidGaussianPolicy>(shape, std::move(theta));
  }
};

}  // namespace

const PolicyClass& sigmoidGaussianClass() {
  static const SigmoidGaussianClass c;
  return c;
}

}  // namespace crawler::policy
