// Rollout: one episode of a policy in an Env, recorded as an Episode.
//
// The stream layout, one for every learner, evaluation and command: a caller that runs K
// episodes from one engine `rng` first draws, for each episode k = 0..K-1 in order, its reset
// seed rng() and then its action seed rng() (drawEpisodeSeeds), before any episode runs; episode
// k then resets with its reset seed and samples its actions from its own core::Rng(action seed).
// So the episodes are independent of one another and of the order they run in: they can run at
// once (learn/env_pool.hpp), and `rng` ends in the same state whatever ran. (Mean actions draw
// nothing from the action stream; the action seed is drawn all the same.)
#pragma once

#include <cstdint>
#include <vector>

#include "crawler/core/episode.hpp"
#include "crawler/env/env.hpp"
#include "crawler/env/episode.hpp"
#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/env_pool.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

enum class Actions { Sampled, Mean };  // drawn from the policy, or its mean (rng unused)

// One episode's seeds (the layout above).
struct EpisodeSeeds {
  std::uint64_t reset = 0;    // Env::reset(reset)
  std::uint64_t actions = 0;  // its actions are drawn from core::Rng(actions)
};
// reset = rng(), then actions = rng().
EpisodeSeeds drawEpisodeSeeds(core::Rng& rng);
// The seeds of `episodes` episodes, drawn in order.
std::vector<EpisodeSeeds> drawEpisodeSeeds(core::Rng& rng, int episodes);

// A policy as a Controller of the one episode loop (env/episode.hpp): actions drawn from `rng`,
// or the mean action.
class PolicyController final : public env::Controller {
 public:
  PolicyController(const policy::Policy& policy, core::Rng& rng, Actions actions = Actions::Sampled);
  Eigen::VectorXd act(const Eigen::VectorXd& observation, int t) override;

 private:
  const policy::Policy& policy_;
  core::Rng& rng_;
  Actions actions_;
};

// env::runEpisode of a PolicyController: resets `env` with `reset_seed` and takes up to
// `steps` decisions, actions drawn from `rng` (or the mean action); a faulted episode is worth
// 0 (env/episode.hpp's fault rule). Every learner, evaluation and `crawler eval` values
// episodes through here. Throws std::invalid_argument when the policy's shape is not the env's.
core::Episode runEpisode(env::Env& env, const policy::Policy& policy, int steps,
                         std::uint64_t reset_seed, core::Rng& rng,
                         Actions actions = Actions::Sampled);

// One episode an algorithm asked for (learn/algorithm.hpp), actions sampled from `rng`; an
// online learner's after_step hook is called after every step and its parameters act next.
core::Episode runRequest(env::Env& env, const policy::PolicyShape& shape,
                         const EpisodeRequest& request, std::uint64_t reset_seed, core::Rng& rng);

// What an evaluation keeps of one episode, and the episodes' outcomes counted up (in order):
// runEpisodes below and the learner's background evaluation (learn/learner.cpp) share both.
struct EpisodeOutcome {
  double value = 0.0;  // Episode::meanReward
  int length = 0;      // decisions taken
  bool faulted = false;
  bool fell = false;
};
EpisodeOutcome outcomeOf(const core::Episode& episode);

// `episodes` episodes of one policy, the evaluation protocol of every learner and command: the
// seeds of every episode drawn from `rng` first (the layout above), then the episodes run, on
// the pool's Envs at once when it is parallel; the values come back in episode order, so the
// result is the same for every pool.
struct EpisodeValues {
  std::vector<double> values;   // Episode::meanReward of each episode
  std::uint64_t env_steps = 0;  // decisions taken in all
  int faulted = 0;              // episodes ended by a Fault
  int fell = 0;                 // episodes ended by the fall rule (env/episode.hpp)
  double mean() const;          // of values (NaN when empty)
};
EpisodeValues tally(const std::vector<EpisodeOutcome>& outcomes);
EpisodeValues runEpisodes(EnvPool& pool, const policy::Policy& policy, int episodes, int steps,
                          core::Rng& rng, Actions actions = Actions::Sampled);
EpisodeValues runEpisodes(env::Env& env, const policy::Policy& policy, int episodes, int steps,
                          core::Rng& rng, Actions actions = Actions::Sampled);  // serial

}  // namespace crawler::learn
