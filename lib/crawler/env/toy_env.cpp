#include "crawler/env/toy_env.hpp"

#include <stdexcept>

namespace crawler::env {

namespace {

Box unitBox(Eigen::Index n) {
  return Box{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n)};
}

void requireUnit(const Eigen::VectorXd& v, const char* what) {
  if (v.size() < 1 || !((v.array() >= 0.0) && (v.array() <= 1.0)).all())
    throw std::invalid_argument(std::string("TargetEnv: ") + what + " must lie in [0,1]^n, n>=1");
}

// SplitMix64 step: a self-contained stream so the env does not depend on <random>'s engines.
double unitFromSeed(std::uint64_t& s) {
  s += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = s;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

TargetEnv::TargetEnv(Eigen::VectorXd x0, Eigen::VectorXd target)
    : x0_(std::move(x0)), target_(std::move(target)) {
  requireUnit(x0_, "x0");
  requireUnit(target_, "target");
  spaces_ = Spaces{unitBox(x0_.size()), unitBox(target_.size())};
}

Eigen::VectorXd TargetEnv::reset(std::uint64_t /*seed*/) {
  return x0_;
}

double TargetEnv::reward(const Eigen::VectorXd& action) const {
  return 1.0 - (action - target_).squaredNorm() / static_cast<double>(target_.size());
}

StepResult TargetEnv::step(const Eigen::VectorXd& action) {
  if (action.size() != target_.size())
    throw std::invalid_argument("TargetEnv::step: action has the wrong size");
  ++steps_;
  StepResult r;
  r.observation = x0_;
  r.reward = reward(action);
  r.sim_seconds = 1.0;
  r.substeps = 1;
  return r;
}

double TargetEnv::expectedReward(const Eigen::VectorXd& mean,
                                 const Eigen::VectorXd& variance) const {
  return 1.0 -
         (variance.sum() + (mean - target_).squaredNorm()) / static_cast<double>(target_.size());
}

std::string TargetEnv::describe() const {
  return "TargetEnv(S=" + std::to_string(x0_.size()) + ", J=" + std::to_string(target_.size()) +
         ")";
}

ToyCrawlerEnv::ToyCrawlerEnv()
    : spaces_{unitBox(2), unitBox(2)}, state_(Eigen::VectorXd::Zero(2)) {}

Eigen::VectorXd ToyCrawlerEnv::reset(std::uint64_t seed) {
  std::uint64_t s = seed;
  state_(0) = unitFromSeed(s);
  state_(1) = unitFromSeed(s);
  return state_;
}

StepResult ToyCrawlerEnv::step(const Eigen::VectorXd& action) {
  if (action.size() != 2) throw std::invalid_argument("ToyCrawlerEnv::step: action needs size 2");
  ++steps_;
  StepResult r;
  const Eigen::VectorXd a = action.cwiseMax(0.0).cwiseMin(1.0);
  r.reward = (state_(0) - a(0)) * (state_(1) + a(1) - 1.0);
  state_ = a;
  r.observation = state_;
  r.sim_seconds = 1.0;
  r.substeps = 1;
  return r;
}

std::string ToyCrawlerEnv::describe() const {
  return "ToyCrawlerEnv(S=2, J=2)";
}

}  // namespace crawler::env
