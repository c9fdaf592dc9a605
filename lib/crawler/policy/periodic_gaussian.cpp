#include "crawler/policy/periodic_gaussian.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "crawler/policy/sigmoid_gaussian.hpp"  // sigmoid
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::policy {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

[[noreturn]] void needsTime() {
  throw std::logic_error(
      "periodic-gaussian: its actions depend on the decision index t: call sampleAt, meanAt, "
      "logProbAt or gradLogProbAt");
}

class PeriodicGaussianClass : public PolicyClass {
 public:
  // sigma_i = floor + span sigmoid(s_i), written `sigma` in the description
  PeriodicGaussianClass(const char* name, const char* sigma, double floor, double span)
      : sigma_floor(floor),
        sigma_span(span),
        name_(name),
        description_(
            "per joint i, block (b, a1, c1, a2, c2, s, f_1..f_T), then theta_w: w = pi "
            "sigmoid(theta_w); at decision t, mu_i = sigmoid(b + a1 sin(wt) + c1 cos(wt) + a2 "
            "sin(2wt) + c2 cos(2wt) + f . touch), sigma_i = " +
            std::string(sigma) + "; actions N(mu, sigma^2) truncated to [0,1]") {}
  const char* name() const override { return name_; }
  const char* description() const override { return description_.c_str(); }
  int parameterCount(int observation_size, int action_size) const override {
    return PeriodicGaussianPolicy::parameterCount(observation_size, action_size);
  }
  std::unique_ptr<Policy> make(const PolicyShape& shape, Eigen::VectorXd theta) const override {
    return std::make_unique<PeriodicGaussianPolicy>(shape, std::move(theta));
  }

  const double sigma_floor, sigma_span;

 private:
  const char* name_;
  std::string description_;
};

}  // namespace

PeriodicGaussianPolicy::PeriodicGaussianPolicy(PolicyShape shape, Eigen::VectorXd theta)
    : shape_(shape), theta_(std::move(theta)) {
  if (shape_.observation_size < 1 || shape_.action_size < 1 ||
      shape_.observation_size < shape_.action_size)
    throw std::invalid_argument(
        "PeriodicGaussianPolicy: shape needs S >= J >= 1 (the joint "
        "positions, then the touch bits)");
  if (!isPeriodicGaussian(*shape_.policy_class))
    throw std::invalid_argument(std::string("PeriodicGaussianPolicy: the shape is of class ") +
                                shape_.policy_class->name());
  if (theta_.size() != shape_.parameterCount())
    throw std::invalid_argument("PeriodicGaussianPolicy: theta has " +
                                std::to_string(theta_.size()) + " parameters, shape needs " +
                                std::to_string(shape_.parameterCount()));
  if (!theta_.allFinite())
    throw std::invalid_argument("PeriodicGaussianPolicy: theta is not finite");
  touch_ = shape_.observation_size - shape_.action_size;
  omega_ = kPi * sigmoid(theta_(theta_.size() - 1));
  const auto& noise = static_cast<const PeriodicGaussianClass&>(*shape_.policy_class);
  floor_ = noise.sigma_floor;
  span_ = noise.sigma_span;
  sigma_.resize(shape_.action_size);
  for (int i = 0; i < shape_.action_size; ++i)
    sigma_(i) = floor_ + span_ * sigmoid(theta_(i * block() + 5));
}

PeriodicGaussianPolicy::Harmonics PeriodicGaussianPolicy::harmonics(int t) const {
  const double wt = omega_ * t;
  return {std::sin(wt), std::cos(wt), std::sin(2 * wt), std::cos(2 * wt)};
}

double PeriodicGaussianPolicy::argument(const Eigen::VectorXd& x, const Harmonics& h, int i) const {
  const double* p = theta_.data() + static_cast<Eigen::Index>(i) * block();
  double u = p[0] + p[1] * h.s1 + p[2] * h.c1 + p[3] * h.s2 + p[4] * h.c2;
  const int j = shape_.action_size;
  for (int k = 0; k < touch_; ++k) u += p[kTermsPerJoint + k] * x(j + k);
  return u;
}

Eigen::VectorXd PeriodicGaussianPolicy::meanAt(const Eigen::VectorXd& x, int t) const {
  if (x.size() != shape_.observation_size)
    throw std::invalid_argument("PeriodicGaussianPolicy: observation of size " +
                                std::to_string(x.size()) + ", shape needs " +
                                std::to_string(shape_.observation_size));
  const Harmonics h = harmonics(t);  // the phase is shared: once per decision, not per joint
  Eigen::VectorXd mu(shape_.action_size);
  for (int i = 0; i < shape_.action_size; ++i) mu(i) = sigmoid(argument(x, h, i));
  return mu;
}

Eigen::VectorXd PeriodicGaussianPolicy::sampleAt(const Eigen::VectorXd& x, int t,
                                                 core::Rng& rng) const {
  const Eigen::VectorXd mu = meanAt(x, t);
  Eigen::VectorXd a(shape_.action_size);
  for (int i = 0; i < shape_.action_size; ++i)
    a(i) = sampleTruncNormal(mu(i), sigma_(i), rng, kMaxResampleTries);
  return a;
}

double PeriodicGaussianPolicy::logProbAt(const Eigen::VectorXd& x, int t,
                                         const Eigen::VectorXd& a) const {
  const Eigen::VectorXd mu = meanAt(x, t);
  if (a.size() != shape_.action_size)
    throw std::invalid_argument("PeriodicGaussianPolicy: action of the wrong size");
  double lp = 0.0;
  for (int i = 0; i < shape_.action_size; ++i) lp += truncLogDensity(a(i), mu(i), sigma_(i));
  return lp;
}

Eigen::VectorXd PeriodicGaussianPolicy::gradLogProbAt(const Eigen::VectorXd& x, int t,
                                                      const Eigen::VectorXd& a) const {
  if (x.size() != shape_.observation_size || a.size() != shape_.action_size)
    throw std::invalid_argument("PeriodicGaussianPolicy: observation or action of the wrong size");
  const Harmonics h = harmonics(t);  // once, for the mean and the gradient
  const double s1 = h.s1, c1 = h.c1, s2 = h.s2, c2 = h.c2;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(theta_.size());
  const double sw = omega_ / kPi;  // sigmoid(theta_w)
  const double domega = kPi * sw * (1.0 - sw);
  const int j = shape_.action_size;
  for (int i = 0; i < j; ++i) {
    const double mu = sigmoid(argument(x, h, i));
    const LogNormaliserGrad d = truncLogDensityGrad(a(i), mu, sigma_(i));
    const double du = d.d_mu * mu * (1.0 - mu);  // d log pi / d u_i
    const Eigen::Index o = static_cast<Eigen::Index>(i) * block();
    const double* p = theta_.data() + o;
    g(o + 0) = du;
    g(o + 1) = du * s1;
    g(o + 2) = du * c1;
    g(o + 3) = du * s2;
    g(o + 4) = du * c2;
    const double q = (sigma_(i) - floor_) / span_;  // sigma_i = floor_ + span_ q (the bits of
                                                    // before for the span 1 of periodic-gaussian)
    g(o + 5) = d.d_sigma * span_ * q * (1.0 - q);
    for (int k = 0; k < touch_; ++k) g(o + kTermsPerJoint + k) = du * x(j + k);
    // d u_i / d w, through every joint's phase
    const double dudw = t * (p[1] * c1 - p[2] * s1) + 2.0 * t * (p[3] * c2 - p[4] * s2);
    g(theta_.size() - 1) += du * dudw * domega;
  }
  return g;
}

Eigen::VectorXd PeriodicGaussianPolicy::sample(const Eigen::VectorXd&, core::Rng&) const {
  needsTime();
}
Eigen::VectorXd PeriodicGaussianPolicy::mean(const Eigen::VectorXd&) const {
  needsTime();
}
double PeriodicGaussianPolicy::logProb(const Eigen::VectorXd&, const Eigen::VectorXd&) const {
  needsTime();
}
Eigen::VectorXd PeriodicGaussianPolicy::gradLogProb(const Eigen::VectorXd&,
                                                    const Eigen::VectorXd&) const {
  needsTime();
}

const PolicyClass& periodicGaussianClass() {
  static const PeriodicGaussianClass c("periodic-gaussian", "sigmoid(s) + 0.1",
                                       PeriodicGaussianPolicy::kSigmaFloor, 1.0);
  return c;
}

const PolicyClass& periodicGaussianFineClass() {
  static const PeriodicGaussianClass c("periodic-gaussian-fine", "0.03 + 0.05 sigmoid(s)",
                                       PeriodicGaussianPolicy::kFineSigmaFloor,
                                       PeriodicGaussianPolicy::kFineSigmaSpan);
  return c;
}

bool isPeriodicGaussian(const PolicyClass& policy_class) {
  return &policy_class == &periodicGaussianClass() || &policy_class == &periodicGaussianFineClass();
}

}  // namespace crawler::policy
