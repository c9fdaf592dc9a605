#include "crawler/learn/methods/cem.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace crawler::learn {

void CemSettings::fields(core::FieldVisitor& v) {
  v.visit({"population", "CEM: candidates per round", 2, 100000}, population);
  v.visit({"elite_fraction", "CEM: refit to the best ceil(fraction x population), in (0, 1]", 1e-6,
           1},
          elite_fraction);
  v.visit({"smoothing", "CEM: m <- smoothing x elite mean + (1 - smoothing) x m, in (0, 1]", 1e-6,
           1},
          smoothing);
  v.visit({"init_stddev", "CEM: the initial spread s of every parameter (the mean starts at 0)",
           1e-9, 100},
          init_stddev);
  v.visit({"extra_stddev", "CEM: spread added to s, decaying linearly to 0 over the budget", 0, 100},
          extra_stddev);
  v.visit({"episodes", "CEM: sampled episodes valuing each candidate", 1, 100000}, episodes);
  v.visit({"episode_steps", "M: steps of every training episode", 1, 1000000}, episode_steps);
}

CemRule CemSettings::rule() const {
  CemRule r;
  r.population = population;
  r.elite_fraction = elite_fraction;
  r.smoothing = smoothing;
  r.init_stddev = init_stddev;
  r.extra_stddev = extra_stddev;
  return r;
}

std::uint64_t CemSettings::roundSteps() const {
  return std::uint64_t(population) * std::uint64_t(episodes) * std::uint64_t(episode_steps);
}

Cem::Cem(const CemSettings& settings, const policy::PolicyShape& shape, std::uint64_t budget)
    : settings_(settings),
      budget_(budget),
      state_(settings.rule(), Eigen::VectorXd::Zero(shape.parameterCount())) {}

std::vector<EpisodeRequest> Cem::ask(core::Rng& rng) {
  const double progress =
      budget_ > 0 ? static_cast<double>(spent_) / static_cast<double>(budget_) : 0.0;
  std::vector<EpisodeRequest> out;
  out.reserve(static_cast<std::size_t>(settings_.population * settings_.episodes));
  for (const Eigen::VectorXd& c : state_.sample(rng, progress))
    for (int e = 0; e < settings_.episodes; ++e) out.push_back({c, settings_.episode_steps, {}});
  return out;
}

void Cem::tell(std::vector<core::Episode> episodes, core::Rng&) {
  const auto per = static_cast<std::size_t>(settings_.episodes);
  if (episodes.size() != state_.candidates().size() * per)
    throw std::logic_error("Cem::tell: " + std::to_string(episodes.size()) + " episodes for " +
                           std::to_string(state_.candidates().size()) + " candidates");
  std::vector<double> values(state_.candidates().size(), 0.0);
  for (std::size_t k = 0; k < episodes.size(); ++k) {
    values[k / per] += episodes[k].meanReward();
    spent_ += std::uint64_t(episodes[k].length());
  }
  for (double& v : values) v /= static_cast<double>(per);
  state_.refit(values, spent_);
}

double Cem::bestValue() const {
  return state_.rounds() > 0 ? state_.lastRound().elite_mean
                             : std::numeric_limits<double>::quiet_NaN();
}

Diagnostics Cem::diagnostics() const {
  Diagnostics d;
  if (state_.rounds() > 0) d.push_back({"population_mean", state_.lastRound().population_mean});
  return d;
}

void Cem::save(core::BinaryWriter& w) const {
  state_.save(w);
  w.u64(spent_);
  w.u64(budget_);
}

void Cem::load(core::BinaryReader& r) {
  state_.load(r);
  spent_ = r.u64();
  budget_ = r.u64();
}

MethodInfo cemMethod() {
  MethodInfo m;
  m.name = "cem";
  m.description =
      "the cross-entropy method: a round of candidates, each valued by a few episodes, refit "
      "to the elite";
  m.iteration = "round";
  m.defaults = [] { return std::make_unique<CemSettings>(); };
  m.make = [](const MethodContext& ctx) -> std::unique_ptr<Algorithm> {
    return std::make_unique<Cem>(dynamic_cast<const CemSettings&>(ctx.settings), ctx.shape,
                                 ctx.budget);
  };
  m.first_iteration_steps = [](const MethodSettings& s) {
    return dynamic_cast<const CemSettings&>(s).roundSteps();
  };
  m.describe_first_iteration = [](const MethodSettings& s) {
    const auto& c = dynamic_cast<const CemSettings&>(s);
    return "the first round (" + std::to_string(c.population) + " candidates x " +
           std::to_string(c.episodes) + " episodes x " + std::to_string(c.episode_steps) +
           " = " + std::to_string(c.roundSteps()) + " env steps)";
  };
  return m;
}

}  // namespace crawler::learn
