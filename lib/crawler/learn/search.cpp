#include "crawler/learn/search.hpp"

#include "crawler/core/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "crawler/learn/rollout.hpp"
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::learn {

void CemConfig::validate() const {
  auto bad = [](const char* field, const char* why) {
    throw std::invalid_argument(std::string("search config: ") + field + " " + why);
  };
  if (population < 2) bad("population", "must be >= 2");
  if (!(elite_fraction > 0.0 && elite_fraction <= 1.0)) bad("elite_fraction", "must be in (0, 1]");
  if (!(smoothing > 0.0 && smoothing <= 1.0)) bad("smoothing", "must be in (0, 1]");
  if (!(init_stddev > 0.0 && std::isfinite(init_stddev))) bad("init_stddev", "must be > 0");
  if (!(extra_stddev >= 0.0 && std::isfinite(extra_stddev))) bad("extra_stddev", "must be >= 0");
  if (lower && upper && !(*lower < *upper)) bad("lower", "must be < upper");
  if (final_candidates < 0) bad("final_candidates", "must be >= 0");
  if (candidate_steps < 1) bad("candidate_steps", "must be >= 1");
  if (final_steps < 1) bad("final_steps", "must be >= 1");
}

namespace {

int eliteCount(const CemConfig& c) {
  return std::max(1, static_cast<int>(std::ceil(c.elite_fraction * c.population)));
}
std::uint64_t finalists(const CemConfig& c) {
  return 1 + static_cast<std::uint64_t>(std::min(c.final_candidates, eliteCount(c)));
}
std::uint64_t roundSteps(const CemConfig& c) {
  return static_cast<std::uint64_t>(c.population) * c.candidate_steps;
}
std::uint64_t finalSteps(const CemConfig& c) {
  return finalists(c) * c.final_steps;
}

}  // namespace

std::uint64_t cemMinimumBudget(const CemConfig& c) {
  return roundSteps(c) + finalSteps(c);
}

std::string describeCemMinimum(const CemConfig& c) {
  return "one round (" + std::to_string(c.population) + " candidates x " +
         std::to_string(c.candidate_steps) + " steps) and the final re-valuation (" +
         std::to_string(finalists(c)) + " x " + std::to_string(c.final_steps) +
         " steps) = " + std::to_string(cemMinimumBudget(c)) + " env steps";
}

CemResult crossEntropySearch(const CemConfig& c, const Eigen::VectorXd& init_mean,
                             const SearchObjective& objective, std::uint64_t budget,
                             std::uint64_t seed, const RoundSink& sink) {
  c.validate();
  const Eigen::Index d = init_mean.size();
  if (d < 1) throw std::invalid_argument("crossEntropySearch: empty search space");
  core::Rng sample_rng(core::mixSeed(seed, core::stream::kSearchCandidates));
  core::Rng value_rng(core::mixSeed(seed, core::stream::kSearchEpisodes));
  auto clip = [&](Eigen::VectorXd x) {
    if (c.lower) x = x.cwiseMax(*c.lower);
    if (c.upper) x = x.cwiseMin(*c.upper);
    return x;
  };
  Eigen::VectorXd m = clip(init_mean);
  Eigen::VectorXd s = Eigen::VectorXd::Constant(d, c.init_stddev);
  const int n_elite = eliteCount(c);
  if (budget < cemMinimumBudget(c))
    throw std::invalid_argument("search: a budget of " + std::to_string(budget) +
                                " env steps does not cover " + describeCemMinimum(c));
  CemResult out;
  // an objective charging more than it declared would break the cap
  auto value = [&](const Eigen::VectorXd& x, bool fin) {
    const std::uint64_t before = out.env_steps;
    const double v = objective(x, value_rng, out.env_steps, fin);
    if (out.env_steps - before > (fin ? c.final_steps : c.candidate_steps))
      throw std::logic_error("search: a valuation charged " +
                             std::to_string(out.env_steps - before) + " env steps, more than the " +
                             std::to_string(fin ? c.final_steps : c.candidate_steps) + " declared");
    return v;
  };
  std::vector<Eigen::VectorXd> cand(static_cast<std::size_t>(c.population));
  std::vector<double> values(static_cast<std::size_t>(c.population));
  std::vector<int> order(static_cast<std::size_t>(c.population));
  std::vector<Eigen::VectorXd> elite;
  int round = 0;
  while (out.env_steps + roundSteps(c) + finalSteps(c) <= budget) {
    const double progress = static_cast<double>(out.env_steps) / static_cast<double>(budget);
    const double extra = c.extra_stddev * std::max(0.0, 1.0 - progress);
    for (int k = 0; k < c.population; ++k) {
      Eigen::VectorXd x(d);
      for (Eigen::Index i = 0; i < d; ++i)
        x[i] = m[i] + std::sqrt(s[i] * s[i] + extra * extra) * core::standardNormal(sample_rng);
      cand[static_cast<std::size_t>(k)] = clip(std::move(x));
      values[static_cast<std::size_t>(k)] = value(cand[static_cast<std::size_t>(k)], false);
    }
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return values[static_cast<std::size_t>(a)] > values[static_cast<std::size_t>(b)];
    });
    Eigen::VectorXd em = Eigen::VectorXd::Zero(d), ev = Eigen::VectorXd::Zero(d);
    elite.clear();
    double elite_sum = 0.0;
    for (int r = 0; r < n_elite; ++r) {
      elite.push_back(cand[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])]);
      em += elite.back();
      elite_sum += values[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])];
    }
    em /= n_elite;
    for (const auto& e : elite) ev += (e - em).cwiseAbs2();
    ev /= n_elite;
    m = clip(c.smoothing * em + (1.0 - c.smoothing) * m);
    s = (c.smoothing * ev.cwiseSqrt() + (1.0 - c.smoothing) * s).eval();
    CemRound rec;
    rec.round = ++round;
    rec.env_steps = out.env_steps;
    rec.best = values[static_cast<std::size_t>(order[0])];
    rec.elite_mean = elite_sum / n_elite;
    rec.population_mean =
        std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(c.population);
    rec.stddev_mean = s.mean();
    out.rounds.push_back(rec);
    if (sink) sink(rec);
  }
  // the incumbent: the final mean and the best of the last elite, re-valued on fresh episodes
  std::vector<Eigen::VectorXd> finalists{m};
  for (int r = 0; r < std::min<int>(c.final_candidates, static_cast<int>(elite.size())); ++r)
    finalists.push_back(elite[static_cast<std::size_t>(r)]);
  out.best_value = -std::numeric_limits<double>::infinity();
  for (const auto& f : finalists) {
    const double v = value(f, true);
    if (v > out.best_value) {
      out.best_value = v;
      out.best = f;
    }
  }
  return out;
}

env::KeyframeGait gaitFromVector(const Eigen::VectorXd& x, int action_size) {
  if (action_size < 1 || x.size() % action_size != 0)
    throw std::invalid_argument("gaitFromVector: size is not a multiple of the action size");
  std::vector<Eigen::VectorXd> frames;
  for (Eigen::Index k = 0; k < x.size() / action_size; ++k)
    frames.push_back(x.segment(k * action_size, action_size).cwiseMax(0.0).cwiseMin(1.0));
  return env::KeyframeGait(std::move(frames));
}

double GaitValues::mean() const {
  return core::mean(values);
}

namespace {

// A keyframe gait whose every target is drawn from N(keyframe, noise^2) truncated to [0,1].
class NoisyGait final : public env::Controller {
 public:
  NoisyGait(env::KeyframeGait gait, double noise, core::Rng& rng)
      : gait_(std::move(gait)), noise_(noise), rng_(rng) {}
  void restart() override { gait_.restart(); }
  Eigen::VectorXd act(const Eigen::VectorXd& x, int t) override {
    Eigen::VectorXd a = gait_.act(x, t);
    for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = policy::sampleTruncNormal(a[i], noise_, rng_);
    return a;
  }
  void observe(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a,
               const env::StepResult& r) override {
    gait_.observe(x, t, a, r);
  }

 private:
  env::KeyframeGait gait_;
  double noise_;
  core::Rng& rng_;
};

}  // namespace

GaitValues runGaitEpisodes(EnvPool& pool, const env::KeyframeGait& gait, int episodes,
                           int steps, double noise, core::Rng& rng) {
  if (gait.keyframes()[0].size() != pool.first().spaces().action.size())
    throw std::invalid_argument("gait: keyframe size does not match the robot's action size " +
                                std::to_string(pool.first().spaces().action.size()));
  if (!(noise >= 0.0 && std::isfinite(noise)))
    throw std::invalid_argument("gait: noise must be a finite value >= 0");
  const std::vector<EpisodeSeeds> seeds = drawEpisodeSeeds(rng, episodes);
  std::vector<env::EpisodeRun> runs(seeds.size());
  pool.forEach(seeds.size(), [&](env::Env& env, std::size_t k) {
    core::Rng noise_rng(seeds[k].actions);
    env::KeyframeGait exact = gait;
    NoisyGait noisy(gait, noise, noise_rng);
    env::Controller& c = noise > 0.0 ? static_cast<env::Controller&>(noisy) : exact;
    runs[k] = env::runEpisode(env, c, steps, seeds[k].reset);
  });
  GaitValues out;
  for (const env::EpisodeRun& r : runs) {
    out.env_steps += static_cast<std::uint64_t>(r.episode.length());
    out.sim_seconds += r.sim_seconds;
    out.values.push_back(env::inOrderMean(r.episode));
  }
  return out;
}

GaitValues runGaitEpisodes(env::Env& env, const env::KeyframeGait& gait, int episodes, int steps,
                           double noise, core::Rng& rng) {
  EnvPool serial(env);
  return runGaitEpisodes(serial, gait, episodes, steps, noise, rng);
}

}  // namespace crawler::learn
