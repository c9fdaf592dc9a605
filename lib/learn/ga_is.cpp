#include "crawler/learn/ga_is.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "crawler/ga/undx.hpp"
#include "crawler/is/per_decision.hpp"

namespace crawler::learn {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

GaIsLearner::GaIsLearner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed)
    : Learner(config, shape, seed), pool_(shape), last_ess_mean_(kNaN), last_ess_min_(kNaN) {
  for (int j = 0; j < config.ga.population; ++j)
    initial_.push_back(randomParameters(config.ga.init_stddev));
}

std::vector<Eigen::VectorXd> GaIsLearner::population() const {
  if (!initialised_) return initial_;
  std::vector<Eigen::VectorXd> out;
  for (int j = 0; j < pool_.size(); ++j) out.push_back(pool_.theta(j));
  return out;
}

is::Estimate GaIsLearner::estimate(const Eigen::VectorXd& theta) const {
  if (!initialised_) return is::Estimate{};
  if (config().ga.estimator == Estimator::PerDecision)
    return is::PerDecisionMixture(pool_).estimate(theta);
  return pool_.shelton(theta);
}

std::vector<is::Estimate> GaIsLearner::memberEstimates() const {
  std::vector<is::Estimate> out;
  if (!initialised_) return out;
  if (config().ga.estimator == Estimator::PerDecision) {
    const is::PerDecisionMixture pd(pool_);
    for (int j = 0; j < pool_.size(); ++j) out.push_back(pd.member(j));
    return out;
  }
  const Eigen::VectorXd mix = pool_.logMixtures();
  for (int j = 0; j < pool_.size(); ++j)
    out.push_back(is::sheltonIs(pool_.logLikelihoods().col(j), mix, pool_.returns()));
  return out;
}

GaIsLearner::Best GaIsLearner::best() const {
  const std::vector<is::Estimate> est = memberEstimates();  // once: O(N^2 M) per-decision
  std::size_t best = 0;
  double best_v = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < est.size(); ++j) {
    if (est[j].value > best_v) {
      best_v = est[j].value;
      best = j;
    }
  }
  return {static_cast<int>(best), est[best].value};
}

Eigen::VectorXd GaIsLearner::bestParameters() const {
  if (!initialised_) return initial_.front();
  return pool_.theta(best().index);
}

double GaIsLearner::bestValue() const {
  if (!initialised_) return kNaN;
  return best().value;
}

std::uint64_t GaIsLearner::nextIterationSteps() const {
  const auto m = static_cast<std::uint64_t>(config().ga.episode_steps);
  return initialised_ ? 2 * m : firstIterationSteps(config());
}

void GaIsLearner::iterate(env::Env& env) {
  const GaConfig& g = config().ga;
  if (!initialised_) {
    std::vector<core::Episode> episodes;
    for (const auto& theta : initial_) episodes.push_back(rollout(env, theta, g.episode_steps));
    pool_.reset(initial_, std::move(episodes));
    initial_.clear();
    initialised_ = true;
    return;
  }
  ++generation_;
  GenerationInfo info;
  info.generation = generation_;
  info.env_steps = envSteps();
  info.parents = ga::pickParents(pool_.size(), rng_);
  const Eigen::VectorXd p1 = pool_.theta(info.parents[0]);
  const Eigen::VectorXd p2 = pool_.theta(info.parents[1]);
  const Eigen::VectorXd& p3 = pool_.theta(info.parents[2]);
  info.parent_parameters = {p1, p2};
  info.children = ga::undxChildren(p1, p2, p3, g.children, g.undx, rng_);

  const bool per_decision = g.estimator == Estimator::PerDecision;
  const Eigen::VectorXd mix = per_decision ? Eigen::VectorXd() : pool_.logMixtures();
  std::optional<is::PerDecisionMixture> pd;
  if (per_decision) pd.emplace(pool_);
  std::vector<double> values;
  for (int k = 0; k < 2; ++k) {
    const int slot = info.parents[std::size_t(k)];
    info.parent_estimates[std::size_t(k)] =
        per_decision ? pd->member(slot)
                     : is::sheltonIs(pool_.logLikelihoods().col(slot), mix, pool_.returns());
    values.push_back(info.parent_estimates[std::size_t(k)].value);
  }
  double ess_sum = 0.0, ess_min = std::numeric_limits<double>::infinity();
  for (const auto& c : info.children) {
    const is::Estimate e = per_decision
                               ? pd->estimate(c)
                               : is::sheltonIs(pool_.logLikelihoodsUnder(c), mix, pool_.returns());
    info.child_estimates.push_back(e);
    values.push_back(e.value);
    ess_sum += e.ess;
    ess_min = std::min(ess_min, e.ess);
  }
  last_ess_mean_ = ess_sum / double(info.children.size());
  last_ess_min_ = ess_min;

  info.survivors = ga::selectSurvivors(values, rng_);
  if (observer_) observer_(info);
  auto member = [&](int family_index) -> const Eigen::VectorXd& {
    return family_index < 2 ? info.parent_parameters[std::size_t(family_index)]
                            : info.children[std::size_t(family_index - 2)];
  };
  const Eigen::VectorXd s1 = member(info.survivors.best);
  const Eigen::VectorXd s2 = member(info.survivors.second);
  core::Episode e1 = rollout(env, s1, g.episode_steps);
  core::Episode e2 = rollout(env, s2, g.episode_steps);
  pool_.replace(info.parents[0], s1, std::move(e1));
  pool_.replace(info.parents[1], s2, std::move(e2));
}

Learner::Diagnostics GaIsLearner::diagnostics() const {
  Diagnostics d;
  d.ess_mean = last_ess_mean_;
  d.ess_min = last_ess_min_;
  if (initialised_) {
    double s = 0.0;
    const std::vector<is::Estimate> est = memberEstimates();
    for (const auto& e : est) s += e.value;
    d.population_mean = s / double(est.size());
  }
  return d;
}

void GaIsLearner::saveState(BinaryWriter& w) const {
  w.u64(initialised_ ? 1 : 0);
  w.u64(generation_);
  w.f64(last_ess_mean_);
  w.f64(last_ess_min_);
  w.u64(initial_.size());
  for (const auto& t : initial_) w.vec(t);
  const is::LikelihoodCache::State s = pool_.state();
  w.u64(s.thetas.size());
  for (std::size_t i = 0; i < s.thetas.size(); ++i) {
    w.vec(s.thetas[i]);
    w.episode(s.episodes[i]);
    w.u64(std::uint64_t(s.row_updates[i]));
  }
  w.mat(s.log_lik);
  w.vec(s.row_ref);
  w.vec(s.row_sum);
  w.vec(s.row_peak);
}

void GaIsLearner::loadState(BinaryReader& r) {
  initialised_ = r.u64() != 0;
  generation_ = r.u64();
  last_ess_mean_ = r.f64();
  last_ess_min_ = r.f64();
  const std::uint64_t ni = r.u64();
  if (ni > std::uint64_t(config().ga.population)) r.fail("initial population too large");
  initial_.clear();
  for (std::uint64_t k = 0; k < ni; ++k) initial_.push_back(r.vec());
  is::LikelihoodCache::State s;
  const std::uint64_t n = r.u64();
  if (n > std::uint64_t(config().ga.population)) r.fail("pool larger than the population");
  for (std::uint64_t i = 0; i < n; ++i) {
    s.thetas.push_back(r.vec());
    s.episodes.push_back(r.episode());
    s.row_updates.push_back(r.i32());
  }
  s.log_lik = r.mat();
  s.row_ref = r.vec();
  s.row_sum = r.vec();
  s.row_peak = r.vec();
  for (const auto& t : initial_)
    if (t.size() != shape().parameterCount()) r.fail("parameter vector of the wrong size");
  if (initialised_ != (n > 0) || initialised_ == (ni > 0)) r.fail("inconsistent GA-IS state");
  pool_.restore(std::move(s));
}

}  // namespace crawler::learn
