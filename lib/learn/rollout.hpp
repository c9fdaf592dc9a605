// Rollout: one episode of a Gaussian policy in an Env, recorded as an Episode.
#pragma once

#include <cstdint>

#include "env/env.hpp"
#include "env/episode.hpp"
#include "policy/gaussian_policy.hpp"

namespace crawler::learn {

// Resets `env` with `reset_seed` and takes up to `steps` decisions, actions drawn from `rng`.
// A Fault ends the episode early: the faulting step is kept (its action was taken, its reward
// is whatever the Env reported, 0 for CrawlerEnv) and `faulted` is set.
env::Episode runEpisode(env::Env& env, const policy::GaussianPolicy& policy, int steps,
                        std::uint64_t reset_seed, policy::Rng& rng);

}  // namespace crawler::learn
