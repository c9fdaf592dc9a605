// Direct searches that give the reference lines of the experiments (Figure 5): the cross-entropy
// method (CEM) over a real vector, with a noisy objective measured in env steps.
//
// Two search spaces use it:
//   - the paper's policy class: theta of a SigmoidGaussianPolicy, valued by the evaluation protocol
//     (episodes of sampled actions from reset): the best found is the class ceiling;
//   - keyframe gaits: K keyframes of J servo targets in [0,1], valued by running the gait
//     (optionally with truncated-normal noise on its targets): the best found is the hand gait.
// Both are seeded and budgeted like `crawler train`: the same seed gives the same search, and
// every env step an objective takes is counted against the budget.
//
// CEM (Rubinstein; as used for policy search by Szita & Lorincz 2006): sample `population`
// candidates from N(m, diag(s^2)), value each, refit m and s to the best `elite_fraction`
// (smoothed), add `extra_stddev` (decaying linearly to 0 over the budget) to s so it does not
// collapse on a noisy objective. The incumbent is the best candidate re-valued with
// `final_episodes` fresh episodes among the last round's elite and the final mean.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/env/env.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/learn/env_pool.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/core/random.hpp"

namespace crawler::learn {

struct CemConfig {
  int population = 40;          // candidates per round (>= 2)
  double elite_fraction = 0.2;  // refit to the best ceil(fraction * population) (in (0, 1])
  double smoothing = 0.7;       // m <- smoothing * elite mean + (1 - smoothing) * m (in (0, 1])
  double init_stddev = 2.0;     // s at the start, every coordinate
  double extra_stddev = 0.5;    // added to s, decaying linearly to 0 at the budget
  std::optional<double> lower, upper;  // box bounds of every coordinate (candidates clipped)
  int final_candidates = 5;     // elite members re-valued at the end (besides the mean)
  // The most env steps one valuation may charge: a candidate's in a round, a finalist's in the
  // final re-valuation (episodes x decisions per episode). They make the budget a hard cap:
  // a round starts only when it and the final re-valuation still fit (>= 1 each).
  std::uint64_t candidate_steps = 0, final_steps = 0;
  void validate() const;        // throws std::invalid_argument naming the field
};

// The fewest env steps a search can be given: one round and the final re-valuation.
std::uint64_t cemMinimumBudget(const CemConfig& config);
// "one round (40 candidates x 100 steps) and the final re-valuation (6 x 600 steps) = 7600
// env steps": what cemMinimumBudget counts, for messages.
std::string describeCemMinimum(const CemConfig& config);

struct CemRound {
  int round = 0;
  std::uint64_t env_steps = 0;  // spent after this round
  double best = 0.0;            // best candidate's value this round (noisy)
  double elite_mean = 0.0;      // mean value of the elite
  double population_mean = 0.0;
  double stddev_mean = 0.0;     // mean of s after the refit
};

struct CemResult {
  Eigen::VectorXd best;         // the incumbent
  double best_value = 0.0;      // its re-valued value (final objective call)
  std::vector<CemRound> rounds;
  std::uint64_t env_steps = 0;  // all env steps, the final re-valuation included
};

// Value of a candidate: it runs episodes in an env with randomness from `rng` and adds the env
// steps it took to `steps`. `final_pass` asks for the (larger) final re-valuation.
using SearchObjective =
    std::function<double(const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps,
                         bool final_pass)>;
using RoundSink = std::function<void(const CemRound&)>;

// Runs rounds while a round and the final re-valuation fit in `budget`, then re-values: the
// env steps spent never pass `budget` (a round is never cut). Throws std::invalid_argument when
// `budget` is below cemMinimumBudget, and std::logic_error when an objective call charges more
// than the config's candidate_steps or final_steps.
CemResult crossEntropySearch(const CemConfig& config, const Eigen::VectorXd& init_mean,
                             const SearchObjective& objective, std::uint64_t budget,
                             std::uint64_t seed, const RoundSink& sink = {});

// A keyframe gait from a flat vector of K * J values (keyframe-major).
env::KeyframeGait gaitFromVector(const Eigen::VectorXd& x, int action_size);

// `episodes` runs of `steps` decisions of the gait from reset, each target drawn from the
// truncated normal N(keyframe, noise^2) on [0,1] when noise > 0 (the policy's sigma floor is
// 0.1), exactly the keyframe when noise = 0. Values are mean reward per step, as for policies
// (a faulted run is worth 0). The seeds follow learn/rollout.hpp's layout (episode k's reset
// seed, then the seed of its noise, all drawn before any episode runs), so the runs go on the
// pool's Envs at once and the values, in episode order, are the same for every pool.
struct GaitValues {
  std::vector<double> values;
  std::uint64_t env_steps = 0;
  double sim_seconds = 0.0;  // all episodes
  double mean() const;
};
GaitValues runGaitEpisodes(EnvPool& pool, const env::KeyframeGait& gait, int episodes,
                           int steps, double noise, core::Rng& rng);
GaitValues runGaitEpisodes(env::Env& env, const env::KeyframeGait& gait, int episodes, int steps,
                           double noise, core::Rng& rng);  // serial

}  // namespace crawler::learn
