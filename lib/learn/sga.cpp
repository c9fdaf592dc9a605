#include "crawler/learn/sga.hpp"

#include <cmath>
#include <limits>

namespace crawler::learn {

SgaLearner::SgaLearner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed)
    : Learner(config, shape, seed), theta_(randomParameters(config.sga.init_stddev)) {}

double SgaLearner::bestValue() const {
  return has_baseline_ ? baseline_ : std::numeric_limits<double>::quiet_NaN();
}

void SgaLearner::iterate(env::Env& env) {
  const SgaConfig& c = config().sga;
  const std::uint64_t reset_seed = rng_();
  Eigen::VectorXd x = env.reset(reset_seed);
  Eigen::VectorXd trace = Eigen::VectorXd::Zero(theta_.size());
  int steps = 0;
  bool faulted = false;
  for (int t = 0; t < c.episode_steps; ++t) {
    const policy::GaussianPolicy p(shape(), theta_);
    const Eigen::VectorXd a = p.sample(x, rng_);
    const Eigen::VectorXd grad = p.gradLogProb(x, a);
    const env::StepResult r = env.step(a);
    ++steps;
    if (!has_baseline_) {
      baseline_ = r.reward;
      has_baseline_ = true;
    }
    trace = grad + c.trace_decay * trace;
    Eigen::VectorXd delta = c.learning_rate * (r.reward - baseline_) * trace;
    const double norm = delta.norm();
    if (c.max_update_norm > 0.0 && norm > c.max_update_norm) delta *= c.max_update_norm / norm;
    if (delta.allFinite()) theta_ += delta;
    baseline_ += c.baseline_rate * (r.reward - baseline_);
    x = r.observation;
    if (r.end == env::StepEnd::Fault) {
      faulted = true;
      break;
    }
  }
  charge(std::uint64_t(steps));
  countEpisode(faulted);
}

void SgaLearner::saveState(BinaryWriter& w) const {
  w.vec(theta_);
  w.f64(baseline_);
  w.u64(has_baseline_ ? 1 : 0);
}

void SgaLearner::loadState(BinaryReader& r) {
  theta_ = r.vec();
  if (theta_.size() != shape().parameterCount()) r.fail("parameter vector of the wrong size");
  baseline_ = r.f64();
  has_baseline_ = r.u64() != 0;
}

}  // namespace crawler::learn
