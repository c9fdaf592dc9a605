#include "crawler/policy/sigmoid_gaussian.hpp"

#include <cmath>
#include <limits>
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
  const int s = shape_.observation_size;
  w_x_ = w_mu_.topRows(s) - w_mu_.bottomRows(s);
  bias_ = w_mu_.bottomRows(s).colwise().sum().transpose();
  log_sigma_norm_ = (sigma_.array().log() + kLogSqrt2Pi).matrix();
  inv_sigma_ = sigma_.cwiseInverse();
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
  double lp = 0.0;
  stepLogProbs(x, a, Eigen::Map<Eigen::VectorXd>(&lp, 1));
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

// Calls step(t, quadratic, keep) for every step t < steps: quadratic = sum over the action
// dimensions of -z^2/2 - log(sigma sqrt(2 pi)), keep = the product over them of Z (the mass of
// N(mu, sigma^2) inside [0, 1]), or quadratic = -inf when an action is outside [0, 1]. Scalar
// loops in a fixed order, so a step's value has the same bits however many steps are evaluated
// together (Eigen's packet math would round the tail of a batch differently).
template <class Step>
void SigmoidGaussianPolicy::forEachStep(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                        const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                        Eigen::Index steps, Step&& step) const {
  const int s = shape_.observation_size;
  if (observations.rows() != s || actions.rows() != shape_.action_size ||
      observations.cols() < steps || actions.cols() < steps)
    throw std::invalid_argument("SigmoidGaussianPolicy: steps do not match the policy's shape");
  for (Eigen::Index t = 0; t < steps; ++t) {
    double quadratic = 0.0, keep = 1.0;
    for (int i = 0; i < shape_.action_size; ++i) {
      double u = bias_(i);
      for (int k = 0; k < s; ++k) u += w_x_(k, i) * observations(k, t);
      const double mu = 1.0 / (1.0 + std::exp(-u));  // 0 when e^-u overflows
      const double a = actions(i, t);
      if (!(a >= 0.0 && a <= 1.0)) quadratic = -std::numeric_limits<double>::infinity();
      const double z = (a - mu) * inv_sigma_(i);
      quadratic += -0.5 * z * z - log_sigma_norm_(i);
      keep *= truncMassInside(mu, inv_sigma_(i));  // 0 <= mu <= 1
    }
    step(t, quadratic, keep);
  }
}

void SigmoidGaussianPolicy::stepLogProbs(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                         const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                         Eigen::Ref<Eigen::VectorXd> out) const {
  forEachStep(
      observations, actions, out.size(),
      [&](Eigen::Index t, double quadratic, double keep) { out(t) = quadratic - std::log(keep); });
}

double SigmoidGaussianPolicy::logProbSum(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                                         const Eigen::Ref<const Eigen::MatrixXd>& actions,
                                         Eigen::Index steps) const {
  // Each step's Z is at least Z(0, 1.1) = 0.32 per action dimension; folding the product into
  // the sum below 1e-250 keeps it far from underflow for any episode length.
  double sum = 0.0, product = 1.0;
  forEachStep(observations, actions, steps, [&](Eigen::Index, double quadratic, double keep) {
    sum += quadratic;
    product *= keep;
    if (product < 1e-250) {
      sum -= std::log(product);
      product = 1.0;
    }
  });
  return sum - std::log(product);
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
