#include "crawler/learn/naive_ga.hpp"

#include <cmath>
#include <limits>

#include "crawler/ga/mgg.hpp"
#include "crawler/ga/undx.hpp"

namespace crawler::learn {

NaiveGaLearner::NaiveGaLearner(const LearnerConfig& config, policy::PolicyShape shape,
                               std::uint64_t seed)
    : Learner(config, shape, seed) {
  for (int j = 0; j < config.ga.population; ++j)
    population_.push_back(randomParameters(config.ga.init_stddev));
  values_.assign(population_.size(), std::numeric_limits<double>::quiet_NaN());
}

int NaiveGaLearner::bestIndex() const {
  if (!initialised_) return 0;
  return ga::rankOrder(values_).front();
}

Eigen::VectorXd NaiveGaLearner::bestParameters() const {
  return population_[std::size_t(bestIndex())];
}

double NaiveGaLearner::bestValue() const {
  return values_[std::size_t(bestIndex())];
}

std::uint64_t NaiveGaLearner::nextIterationSteps() const {
  const GaConfig& g = config().ga;
  if (!initialised_) return firstIterationSteps(config());
  return static_cast<std::uint64_t>(g.episode_steps) * static_cast<std::uint64_t>(g.children);
}

void NaiveGaLearner::iterate(env::Env& env) {
  const GaConfig& g = config().ga;
  if (!initialised_) {
    for (std::size_t j = 0; j < population_.size(); ++j)
      values_[j] = rollout(env, population_[j], g.episode_steps).meanReward();
    initialised_ = true;
    return;
  }
  const std::array<int, 3> p = ga::pickParents(static_cast<int>(population_.size()), rng_);
  const Eigen::VectorXd p1 = population_[std::size_t(p[0])];
  const Eigen::VectorXd p2 = population_[std::size_t(p[1])];
  std::vector<Eigen::VectorXd> family = {p1, p2};
  std::vector<double> values = {values_[std::size_t(p[0])], values_[std::size_t(p[1])]};
  for (auto& c :
       ga::undxChildren(p1, p2, population_[std::size_t(p[2])], g.children, g.undx, rng_)) {
    values.push_back(rollout(env, c, g.episode_steps).meanReward());
    family.push_back(std::move(c));
  }
  const ga::Survivors s = ga::selectSurvivors(values, rng_);
  population_[std::size_t(p[0])] = family[std::size_t(s.best)];
  values_[std::size_t(p[0])] = values[std::size_t(s.best)];
  population_[std::size_t(p[1])] = family[std::size_t(s.second)];
  values_[std::size_t(p[1])] = values[std::size_t(s.second)];
}

Learner::Diagnostics NaiveGaLearner::diagnostics() const {
  Diagnostics d;
  if (initialised_) {
    double s = 0.0;
    for (double v : values_) s += v;
    d.population_mean = s / double(values_.size());
  }
  return d;
}

void NaiveGaLearner::saveState(BinaryWriter& w) const {
  w.u64(initialised_ ? 1 : 0);
  w.u64(population_.size());
  for (std::size_t j = 0; j < population_.size(); ++j) {
    w.vec(population_[j]);
    w.f64(values_[j]);
  }
}

void NaiveGaLearner::loadState(BinaryReader& r) {
  initialised_ = r.u64() != 0;
  const std::uint64_t n = r.u64();
  if (n != std::uint64_t(config().ga.population)) r.fail("population size differs from config");
  population_.clear();
  values_.clear();
  for (std::uint64_t j = 0; j < n; ++j) {
    population_.push_back(r.vec());
    if (population_.back().size() != shape().parameterCount())
      r.fail("parameter vector of the wrong size");
    values_.push_back(r.f64());
  }
}

}  // namespace crawler::learn
