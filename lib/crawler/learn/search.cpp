#include "crawler/learn/search.hpp"

#include "crawler/core/stats.hpp"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "crawler/learn/rollout.hpp"
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::learn {

namespace {

[[noreturn]] void badField(const char* field, const char* why) {
  throw std::invalid_argument(std::string("search config: ") + field + " " + why);
}

}  // namespace

int CemRule::eliteCount() const {
  return std::max(1, static_cast<int>(std::ceil(elite_fraction * population)));
}

void CemRule::validateRule() const {
  if (population < 2) badField("population", "must be >= 2");
  if (!(elite_fraction > 0.0 && elite_fraction <= 1.0))
    badField("elite_fraction", "must be in (0, 1]");
  if (!(smoothing > 0.0 && smoothing <= 1.0)) badField("smoothing", "must be in (0, 1]");
  if (!(init_stddev > 0.0 && std::isfinite(init_stddev))) badField("init_stddev", "must be > 0");
  if (!(extra_stddev >= 0.0 && std::isfinite(extra_stddev)))
    badField("extra_stddev", "must be >= 0");
  if (lower && upper && !(*lower < *upper)) badField("lower", "must be < upper");
}

void CemConfig::validate() const {
  validateRule();
  if (final_candidates < 0) badField("final_candidates", "must be >= 0");
  if (candidate_steps < 1) badField("candidate_steps", "must be >= 1");
  if (final_steps < 1) badField("final_steps", "must be >= 1");
}

// ---- the round ----

CemState::CemState(const CemRule& rule, const Eigen::VectorXd& init_mean) : rule_(rule) {
  rule_.validateRule();
  if (init_mean.size() < 1) throw std::invalid_argument("CEM: empty search space");
  m_ = clip(init_mean);
  s_ = Eigen::VectorXd::Constant(init_mean.size(), rule_.init_stddev);
}

Eigen::VectorXd CemState::clip(Eigen::VectorXd x) const {
  if (rule_.lower) x = x.cwiseMax(*rule_.lower);
  if (rule_.upper) x = x.cwiseMin(*rule_.upper);
  return x;
}

const std::vector<Eigen::VectorXd>& CemState::sample(core::Rng& rng, double progress) {
  const double extra = rule_.extra_stddev * std::max(0.0, 1.0 - progress);
  const Eigen::Index d = m_.size();
  candidates_.resize(static_cast<std::size_t>(rule_.population));
  for (Eigen::VectorXd& c : candidates_) {
    Eigen::VectorXd x(d);
    for (Eigen::Index i = 0; i < d; ++i)
      x[i] = m_[i] + std::sqrt(s_[i] * s_[i] + extra * extra) * core::standardNormal(rng);
    c = clip(std::move(x));
  }
  return candidates_;
}

const CemRound& CemState::refit(const std::vector<double>& values, std::uint64_t env_steps) {
  if (values.size() != candidates_.size() || values.empty())
    throw std::logic_error("CemState::refit: " + std::to_string(values.size()) +
                           " values for " + std::to_string(candidates_.size()) + " candidates");
  const Eigen::Index d = m_.size();
  const int n_elite = rule_.eliteCount();
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return values[static_cast<std::size_t>(a)] > values[static_cast<std::size_t>(b)];
  });
  Eigen::VectorXd em = Eigen::VectorXd::Zero(d), ev = Eigen::VectorXd::Zero(d);
  elite_.clear();
  double elite_sum = 0.0;
  for (int r = 0; r < n_elite; ++r) {
    const auto k = static_cast<std::size_t>(order[static_cast<std::size_t>(r)]);
    elite_.push_back(candidates_[k]);
    em += elite_.back();
    elite_sum += values[k];
  }
  em /= n_elite;
  for (const auto& e : elite_) ev += (e - em).cwiseAbs2();
  ev /= n_elite;
  m_ = clip(rule_.smoothing * em + (1.0 - rule_.smoothing) * m_);
  s_ = (rule_.smoothing * ev.cwiseSqrt() + (1.0 - rule_.smoothing) * s_).eval();
  last_.round += 1;
  last_.env_steps = env_steps;
  last_.best = values[static_cast<std::size_t>(order[0])];
  last_.elite_mean = elite_sum / n_elite;
  last_.population_mean =
      std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  last_.stddev_mean = s_.mean();
  return last_;
}

void CemState::save(core::BinaryWriter& w) const {
  w.vec(m_);
  w.vec(s_);
  w.u64(elite_.size());
  for (const Eigen::VectorXd& e : elite_) w.vec(e);
  w.i64(last_.round);
  w.u64(last_.env_steps);
  w.f64(last_.best);
  w.f64(last_.elite_mean);
  w.f64(last_.population_mean);
  w.f64(last_.stddev_mean);
}

void CemState::load(core::BinaryReader& r) {
  const Eigen::Index d = m_.size();
  m_ = r.vec();
  s_ = r.vec();
  if (m_.size() != d || s_.size() != d) r.fail("CEM state of another dimension");
  const std::uint64_t n = r.u64();
  if (n > static_cast<std::uint64_t>(rule_.population)) r.fail("CEM elite larger than the population");
  elite_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    elite_.push_back(r.vec());
    if (elite_.back().size() != d) r.fail("CEM elite member of another dimension");
  }
  last_.round = r.i32();
  last_.env_steps = r.u64();
  last_.best = r.f64();
  last_.elite_mean = r.f64();
  last_.population_mean = r.f64();
  last_.stddev_mean = r.f64();
  candidates_.clear();
}

// ---- the gait space's driver ----

namespace {

std::uint64_t finalists(const CemConfig& c) {
  return 1 + static_cast<std::uint64_t>(std::min(c.final_candidates, c.eliteCount()));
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
                             const BatchObjective& objective, std::uint64_t budget,
                             std::uint64_t seed, const RoundSink& sink) {
  c.validate();
  if (init_mean.size() < 1) throw std::invalid_argument("crossEntropySearch: empty search space");
  if (budget < cemMinimumBudget(c))
    throw std::invalid_argument("search: a budget of " + std::to_string(budget) +
                                " env steps does not cover " + describeCemMinimum(c));
  core::Rng sample_rng(core::mixSeed(seed, core::stream::kSearchCandidates));
  core::Rng value_rng(core::mixSeed(seed, core::stream::kSearchEpisodes));
  CemState state(c, init_mean);
  CemResult out;
  // an objective charging more than it declared would break the cap
  auto value = [&](const std::vector<Eigen::VectorXd>& xs, bool fin) {
    const std::uint64_t before = out.env_steps;
    std::vector<double> v = objective(xs, value_rng, out.env_steps, fin);
    const std::uint64_t declared = xs.size() * (fin ? c.final_steps : c.candidate_steps);
    if (out.env_steps - before > declared)
      throw std::logic_error("search: " + std::to_string(xs.size()) + " valuations charged " +
                             std::to_string(out.env_steps - before) +
                             " env steps, more than the " + std::to_string(declared) +
                             " declared");
    if (v.size() != xs.size()) throw std::logic_error("search: an objective lost values");
    return v;
  };
  while (out.env_steps + roundSteps(c) + finalSteps(c) <= budget) {
    const double progress = static_cast<double>(out.env_steps) / static_cast<double>(budget);
    const std::vector<Eigen::VectorXd>& cand = state.sample(sample_rng, progress);
    const std::vector<double> values = value(cand, false);
    out.rounds.push_back(state.refit(values, out.env_steps));
    if (sink) sink(out.rounds.back());
  }
  // the incumbent: the final mean and the best of the last elite, re-valued on fresh episodes
  std::vector<Eigen::VectorXd> fin{state.mean()};
  const std::vector<Eigen::VectorXd>& elite = state.elite();
  for (int r = 0; r < std::min<int>(c.final_candidates, static_cast<int>(elite.size())); ++r)
    fin.push_back(elite[static_cast<std::size_t>(r)]);
  const std::vector<double> v = value(fin, true);
  out.best_value = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < fin.size(); ++k)
    if (v[k] > out.best_value) {
      out.best_value = v[k];
      out.best = fin[k];
    }
  return out;
}

CemResult crossEntropySearch(const CemConfig& c, const Eigen::VectorXd& init_mean,
                             const SearchObjective& objective, std::uint64_t budget,
                             std::uint64_t seed, const RoundSink& sink) {
  const BatchObjective one_by_one = [&objective](const std::vector<Eigen::VectorXd>& xs,
                                                 core::Rng& rng, std::uint64_t& steps, bool fin) {
    std::vector<double> v;
    for (const Eigen::VectorXd& x : xs) v.push_back(objective(x, rng, steps, fin));
    return v;
  };
  return crossEntropySearch(c, init_mean, one_by_one, budget, seed, sink);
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

std::vector<GaitValues> runGaitEpisodes(EnvPool& pool, const std::vector<env::KeyframeGait>& gaits,
                                        int episodes, int steps, double noise, core::Rng& rng) {
  const int J = pool.first().spaces().action.size();
  for (const env::KeyframeGait& gait : gaits)
    if (gait.keyframes()[0].size() != J)
      throw std::invalid_argument("gait: keyframe size does not match the robot's action size " +
                                  std::to_string(J));
  if (!(noise >= 0.0 && std::isfinite(noise)))
    throw std::invalid_argument("gait: noise must be a finite value >= 0");
  // gait g's episodes, in order, after gait g-1's: the seeds of one call per gait
  const std::size_t per = static_cast<std::size_t>(std::max(episodes, 0));
  const std::vector<EpisodeSeeds> seeds =
      drawEpisodeSeeds(rng, static_cast<int>(gaits.size() * per));
  std::vector<env::EpisodeRun> runs(seeds.size());
  pool.forEach(seeds.size(), [&](env::Env& env, std::size_t k) {
    const env::KeyframeGait& gait = gaits[k / per];
    core::Rng noise_rng(seeds[k].actions);
    env::KeyframeGait exact = gait;
    NoisyGait noisy(gait, noise, noise_rng);
    env::Controller& c = noise > 0.0 ? static_cast<env::Controller&>(noisy) : exact;
    runs[k] = env::runEpisode(env, c, steps, seeds[k].reset);
  });
  std::vector<GaitValues> out(gaits.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    GaitValues& g = out[k / per];
    g.env_steps += static_cast<std::uint64_t>(runs[k].episode.length());
    g.sim_seconds += runs[k].sim_seconds;
    g.values.push_back(env::inOrderMean(runs[k].episode));
  }
  return out;
}

GaitValues runGaitEpisodes(EnvPool& pool, const env::KeyframeGait& gait, int episodes,
                           int steps, double noise, core::Rng& rng) {
  return std::move(runGaitEpisodes(pool, std::vector<env::KeyframeGait>{gait}, episodes, steps,
                                   noise, rng)
                       .front());
}

BatchObjective gaitObjective(EnvPool& pool, int action_size, int episodes, int final_episodes,
                             int steps, double noise) {
  return [&pool, action_size, episodes, final_episodes, steps, noise](
             const std::vector<Eigen::VectorXd>& xs, core::Rng& rng, std::uint64_t& charged,
             bool fin) {
    std::vector<env::KeyframeGait> gaits;
    for (const Eigen::VectorXd& x : xs) gaits.push_back(gaitFromVector(x, action_size));
    std::vector<double> values;
    for (const GaitValues& v :
         runGaitEpisodes(pool, gaits, fin ? final_episodes : episodes, steps, noise, rng)) {
      charged += v.env_steps;
      values.push_back(v.mean());
    }
    return values;
  };
}

GaitValues runGaitEpisodes(env::Env& env, const env::KeyframeGait& gait, int episodes, int steps,
                           double noise, core::Rng& rng) {
  EnvPool serial(env);
  return runGaitEpisodes(serial, gait, episodes, steps, noise, rng);
}

}  // namespace crawler::learn
