// Rollout: one episode of a policy in an Env, recorded as an Episode.
#pragma once

#include <cstdint>
#include <vector>

#include "crawler/core/episode.hpp"
#include "crawler/env/env.hpp"
#include "crawler/learn/algorithm.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

enum class Actions { Sampled, Mean };  // drawn from the policy, or its mean (rng unused)

// Resets `env` with `reset_seed` and takes up to `steps` decisions, actions drawn from `rng`
// (or the mean action). A Fault ends the episode early: the faulting step is kept (its action
// was taken), `faulted` is set, and every reward of the episode is set to 0: a faulted episode
// is worth 0, whatever its steps earned before the physics blew up (exploding physics throws
// the body about, which would otherwise read as fast crawling). Every learner, evaluation and
// `crawler eval` values episodes through here.
core::Episode runEpisode(env::Env& env, const policy::Policy& policy, int steps,
                         std::uint64_t reset_seed, core::Rng& rng,
                         Actions actions = Actions::Sampled);

// One episode an algorithm asked for (learn/algorithm.hpp), actions sampled from `rng`; an
// online learner's after_step hook is called after every step and its parameters act next.
core::Episode runRequest(env::Env& env, const policy::PolicyShape& shape,
                         const EpisodeRequest& request, std::uint64_t reset_seed, core::Rng& rng);

// `episodes` episodes of one policy, the evaluation protocol of every learner and command: per
// episode a reset seed rng(), then its actions from the same rng.
struct EpisodeValues {
  std::vector<double> values;   // Episode::meanReward of each episode
  std::uint64_t env_steps = 0;  // decisions taken in all
  int faulted = 0;              // episodes ended by a Fault
  double mean() const;          // of values (NaN when empty)
};
EpisodeValues runEpisodes(env::Env& env, const policy::Policy& policy, int episodes, int steps,
                          core::Rng& rng, Actions actions = Actions::Sampled);

}  // namespace crawler::learn
