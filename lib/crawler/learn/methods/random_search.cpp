#include "crawler/learn/methods/random_search.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace crawler::learn {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

void RandomSearchSettings::fields(core::FieldVisitor& v) {
  v.visit({"candidates", "random search: policies drawn per batch", 1, 100000}, candidates);
  v.visit({"init_stddev", "random search: every parameter ~ N(0, init_stddev^2)", 1e-9, 100},
          init_stddev);
  v.visit({"episodes", "random search: sampled episodes valuing each policy", 1, 100000},
          episodes);
  v.visit({"episode_steps", "M: steps of every training episode", 1, 1000000}, episode_steps);
}

std::uint64_t RandomSearchSettings::batchSteps() const {
  return std::uint64_t(candidates) * std::uint64_t(episodes) * std::uint64_t(episode_steps);
}

RandomSearch::RandomSearch(const RandomSearchSettings& settings, const policy::PolicyShape& shape)
    : settings_(settings),
      parameters_(shape.parameterCount()),
      best_(Eigen::VectorXd::Zero(shape.parameterCount())),
      best_value_(kNaN),
      batch_mean_(kNaN) {}

std::vector<EpisodeRequest> RandomSearch::ask(core::Rng& rng) {
  batch_.clear();
  std::vector<EpisodeRequest> out;
  for (int c = 0; c < settings_.candidates; ++c) {
    Eigen::VectorXd theta(parameters_);
    for (Eigen::Index k = 0; k < theta.size(); ++k)
      theta(k) = settings_.init_stddev * core::standardNormal(rng);
    for (int e = 0; e < settings_.episodes; ++e)
      out.push_back({theta, settings_.episode_steps, {}});
    batch_.push_back(std::move(theta));
  }
  return out;
}

void RandomSearch::tell(std::vector<core::Episode> episodes, core::Rng&) {
  const auto per = std::size_t(settings_.episodes);
  if (episodes.size() != batch_.size() * per)
    throw std::logic_error("RandomSearch::tell: " + std::to_string(episodes.size()) +
                           " episodes for " + std::to_string(batch_.size()) + " candidates");
  double sum = 0.0;
  for (std::size_t c = 0; c < batch_.size(); ++c) {
    double value = 0.0;
    for (std::size_t e = 0; e < per; ++e) value += episodes[c * per + e].meanReward();
    value /= double(per);
    sum += value;
    if (std::isnan(best_value_) || value > best_value_) {  // the first of the highest
      best_value_ = value;
      best_ = batch_[c];
    }
  }
  batch_mean_ = sum / double(batch_.size());
  batch_.clear();
}

Diagnostics RandomSearch::diagnostics() const {
  Diagnostics d;
  if (!std::isnan(batch_mean_)) d.push_back({"population_mean", batch_mean_});
  return d;
}

void RandomSearch::save(core::BinaryWriter& w) const {
  w.vec(best_);
  w.f64(best_value_);
  w.f64(batch_mean_);
}

void RandomSearch::load(core::BinaryReader& r) {
  Eigen::VectorXd best = r.vec();
  if (best.size() != parameters_) r.fail("random search: best policy of the wrong size");
  best_ = std::move(best);
  best_value_ = r.f64();
  batch_mean_ = r.f64();
  batch_.clear();
}

MethodInfo randomSearchMethod() {
  MethodInfo m;
  m.name = "random-search";
  m.description =
      "random search: batches of policies drawn as GA-IS's initial population, each valued by "
      "its episodes; the best so far (the baseline a method must beat with the same budget)";
  m.iteration = "batch";
  m.defaults = [] { return std::make_unique<RandomSearchSettings>(); };
  m.make = [](const MethodContext& ctx) -> std::unique_ptr<Algorithm> {
    return std::make_unique<RandomSearch>(dynamic_cast<const RandomSearchSettings&>(ctx.settings),
                                          ctx.shape);
  };
  m.first_iteration_steps = [](const MethodSettings& s) {
    return dynamic_cast<const RandomSearchSettings&>(s).batchSteps();
  };
  m.describe_first_iteration = [](const MethodSettings& s) {
    const auto& c = dynamic_cast<const RandomSearchSettings&>(s);
    return "the first batch (" + std::to_string(c.candidates) + " policies x " +
           std::to_string(c.episodes) + " episodes x " + std::to_string(c.episode_steps) +
           " = " + std::to_string(c.batchSteps()) + " env steps)";
  };
  return m;
}

}  // namespace crawler::learn
