// The cross-entropy method (CEM; Rubinstein, as used for policy search by Szita & Lorincz 2006)
// over a real vector with a noisy objective measured in env steps: one implementation of its
// round (sample, value, refit), CemState, used by both of its drivers:
//   - the learning method `cem` (learn/methods/cem.hpp), an Algorithm run by learn::Learner:
//     `crawler train --method cem` and `crawler search --space policy` (theta of the paper's
//     policy class, valued by sampled episodes: the best found is the class ceiling);
//   - crossEntropySearch below, the driver of `crawler search --space gait`: K keyframes of J
//     servo targets in [0,1], valued by running the gait (optionally with truncated-normal noise
//     on its targets): the best found is the hand gait. A keyframe gait keeps phase state and
//     sees each step's end reason, which a policy::Policy does not, so it is not a policy class
//     and the Learner cannot run it; this driver gives it the same hard budget, threads (a round's
//     episodes at once on an EnvPool, the same bits for every pool) and per-round records.
//
// A round: sample `population` candidates from N(m, diag(s^2 + extra^2)) (clipped into the box),
// value each, refit m and s to the best ceil(elite_fraction * population) (smoothed: m <-
// smoothing * elite mean + (1 - smoothing) * m, the same for s with the elite's sd), where
// extra = extra_stddev * (1 - progress), progress the share of the budget spent, so s does not
// collapse on a noisy objective early.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/core/binary_io.hpp"
#include "crawler/core/random.hpp"
#include "crawler/env/env.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/learn/env_pool.hpp"

namespace crawler::learn {

// The update rule's settings.
struct CemRule {
  int population = 40;          // candidates per round (>= 2)
  double elite_fraction = 0.2;  // refit to the best ceil(fraction * population) (in (0, 1])
  double smoothing = 0.7;       // m <- smoothing * elite mean + (1 - smoothing) * m (in (0, 1])
  double init_stddev = 2.0;     // s at the start, every coordinate
  double extra_stddev = 0.5;    // added to s, decaying linearly to 0 at the budget
  std::optional<double> lower, upper;  // box bounds of every coordinate (candidates clipped)
  int eliteCount() const;
  void validateRule() const;    // throws std::invalid_argument naming the field
};

struct CemRound {
  int round = 0;
  std::uint64_t env_steps = 0;  // spent after this round
  double best = 0.0;            // best candidate's value this round (noisy)
  double elite_mean = 0.0;      // mean value of the elite
  double population_mean = 0.0;
  double stddev_mean = 0.0;     // mean of s after the refit
};

// The search distribution and its round, the one implementation of CEM's update.
class CemState {
 public:
  CemState(const CemRule& rule, const Eigen::VectorXd& init_mean);  // m clipped into the box
  // The round's candidates, drawn from `rng` candidate by candidate, coordinate by coordinate,
  // with extra = extra_stddev * max(0, 1 - progress).
  const std::vector<Eigen::VectorXd>& sample(core::Rng& rng, double progress);
  // Refits m and s to the values of the candidates sample() drew (in their order; ties keep
  // it), and returns the round's record (`env_steps`: spent after the round).
  const CemRound& refit(const std::vector<double>& values, std::uint64_t env_steps);

  const CemRule& rule() const { return rule_; }
  const Eigen::VectorXd& mean() const { return m_; }
  const Eigen::VectorXd& stddev() const { return s_; }
  const std::vector<Eigen::VectorXd>& candidates() const { return candidates_; }
  // The last round's elite, best first (empty before the first refit).
  const std::vector<Eigen::VectorXd>& elite() const { return elite_; }
  int rounds() const { return last_.round; }
  const CemRound& lastRound() const { return last_; }  // round 0 before the first refit

  // The state between rounds (m, s, the last elite and record): load(save()) continues bit for
  // bit. load() r.fail()s on a state of another dimension or population.
  void save(core::BinaryWriter& w) const;
  void load(core::BinaryReader& r);

 private:
  Eigen::VectorXd clip(Eigen::VectorXd x) const;
  CemRule rule_;
  Eigen::VectorXd m_, s_;
  std::vector<Eigen::VectorXd> candidates_, elite_;
  CemRound last_;
};

// crossEntropySearch's settings: the rule, and the final re-valuation of the incumbent (the best
// candidate re-valued with fresh episodes among the last round's elite and the final mean).
struct CemConfig : CemRule {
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
// The values of a round's candidates (or of the finalists) at once, drawing from `rng` as a
// SearchObjective called on each in turn would (so it can run their episodes on threads).
using BatchObjective = std::function<std::vector<double>(
    const std::vector<Eigen::VectorXd>& xs, core::Rng& rng, std::uint64_t& steps,
    bool final_pass)>;
using RoundSink = std::function<void(const CemRound&)>;

// Runs rounds of a CemState while a round and the final re-valuation fit in `budget`, then
// re-values: the env steps spent never pass `budget` (a round is never cut). Candidates are drawn
// from the stream kSearchCandidates of `seed`, the objective's episodes from kSearchEpisodes.
// Throws std::invalid_argument when `budget` is below cemMinimumBudget, and std::logic_error when
// a round or the re-valuation charges more than the config's candidate_steps or final_steps per
// valuation.
CemResult crossEntropySearch(const CemConfig& config, const Eigen::VectorXd& init_mean,
                             const BatchObjective& objective, std::uint64_t budget,
                             std::uint64_t seed, const RoundSink& sink = {});
// The same with candidates valued one by one.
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
// The same for each gait in turn (gait 0's seeds, then gait 1's, ...: the values of calling the
// one-gait form on each), every episode on the pool at once.
std::vector<GaitValues> runGaitEpisodes(EnvPool& pool, const std::vector<env::KeyframeGait>& gaits,
                                        int episodes, int steps, double noise, core::Rng& rng);
GaitValues runGaitEpisodes(env::Env& env, const env::KeyframeGait& gait, int episodes, int steps,
                           double noise, core::Rng& rng);  // serial

// The gait space's objective: each candidate a gait (gaitFromVector with `action_size`), run
// `episodes` times (`final_episodes` in the final pass) for `steps` decisions with `noise`, its
// value the mean (runGaitEpisodes over the batch on `pool`, which must outlive the objective).
BatchObjective gaitObjective(EnvPool& pool, int action_size, int episodes, int final_episodes,
                             int steps, double noise);

}  // namespace crawler::learn
