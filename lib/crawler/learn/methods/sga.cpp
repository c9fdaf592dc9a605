#include "crawler/learn/methods/sga.hpp"

#include <limits>
#include <stdexcept>

namespace crawler::learn {

void SgaSettings::fields(core::FieldVisitor& v) {
  v.visit({"episode_steps", "M: steps per training episode", 1, 1000000}, episode_steps);
  v.visit({"init_stddev", "initial policy parameters ~ N(0, s^2) each", 0, 100}, init_stddev);
  v.visit({"sga_rate",
           "SGA learning rate (0.01 measured best on the default crawler; 0.1 on the toy task)",
           1e-12, 1e6},
          learning_rate);
  v.visit({"sga_trace_decay", "SGA eligibility-trace decay gamma, in [0, 1)", 0, 1}, trace_decay);
  v.visit({"sga_baseline_rate", "SGA reward-baseline rate, in (0, 1]", 0, 1}, baseline_rate);
  v.visit({"sga_max_update_norm", "SGA per-step clip of |delta theta| (0: none)", 0, 1e12},
          max_update_norm);
}

void SgaSettings::validateMore() const {
  if (!(trace_decay < 1.0)) throw std::invalid_argument("sga_trace_decay must be < 1");
  if (!(baseline_rate > 0.0)) throw std::invalid_argument("sga_baseline_rate must be > 0");
}

Sga::Sga(const SgaSettings& settings, policy::PolicyShape shape, core::Rng& rng)
    : settings_(settings), shape_(shape), theta_(shape.parameterCount()) {
  for (Eigen::Index k = 0; k < theta_.size(); ++k)
    theta_(k) = settings_.init_stddev * core::standardNormal(rng);
}

double Sga::bestValue() const {
  return has_baseline_ ? baseline_ : std::numeric_limits<double>::quiet_NaN();
}

std::vector<EpisodeRequest> Sga::ask(core::Rng&) {
  trace_ = Eigen::VectorXd::Zero(theta_.size());
  EpisodeRequest q;
  q.parameters = theta_;
  q.steps = settings_.episode_steps;
  q.after_step = [this](const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a,
                        double reward) -> const Eigen::VectorXd& { return update(x, t, a, reward); };
  return {q};
}

const Eigen::VectorXd& Sga::update(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a,
                                   double reward) {
  const Eigen::VectorXd grad = shape_.make(theta_)->gradLogProbAt(x, t, a);
  if (!has_baseline_) {
    baseline_ = reward;
    has_baseline_ = true;
  }
  trace_ = grad + settings_.trace_decay * trace_;
  Eigen::VectorXd delta = settings_.learning_rate * (reward - baseline_) * trace_;
  const double norm = delta.norm();
  if (settings_.max_update_norm > 0.0 && norm > settings_.max_update_norm)
    delta *= settings_.max_update_norm / norm;
  if (delta.allFinite()) theta_ += delta;
  baseline_ += settings_.baseline_rate * (reward - baseline_);
  return theta_;
}

void Sga::tell(std::vector<core::Episode>, core::Rng&) {}  // it learnt during the episode

void Sga::save(core::BinaryWriter& w) const {
  w.vec(theta_);
  w.f64(baseline_);
  w.u64(has_baseline_ ? 1 : 0);
}

void Sga::load(core::BinaryReader& r) {
  theta_ = r.vec();
  if (theta_.size() != shape_.parameterCount()) r.fail("parameter vector of the wrong size");
  baseline_ = r.f64();
  has_baseline_ = r.u64() != 0;
}

MethodInfo sgaMethod() {
  MethodInfo m;
  m.name = "sga";
  m.description = "Kimura's stochastic gradient ascent with an eligibility trace (per step)";
  m.iteration = "episode";
  m.defaults = [] { return std::make_unique<SgaSettings>(); };
  m.make = [](const MethodContext& ctx) -> std::unique_ptr<Algorithm> {
    return std::make_unique<Sga>(dynamic_cast<const SgaSettings&>(ctx.settings), ctx.shape,
                                 ctx.rng);
  };
  m.first_iteration_steps = [](const MethodSettings& s) {
    return static_cast<std::uint64_t>(dynamic_cast<const SgaSettings&>(s).episode_steps);
  };
  m.describe_first_iteration = [](const MethodSettings& s) {
    return "the first episode (" +
           std::to_string(dynamic_cast<const SgaSettings&>(s).episode_steps) + " env steps)";
  };
  return m;
}

}  // namespace crawler::learn
