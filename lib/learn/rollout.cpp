#include "crawler/learn/rollout.hpp"

#include "crawler/core/stats.hpp"

#include <limits>
#include <stdexcept>

namespace crawler::learn {

core::Episode runEpisode(env::Env& env, const policy::GaussianPolicy& policy, int steps,
                        std::uint64_t reset_seed, core::Rng& rng, Actions actions) {
  const int s = policy.shape().observation_size, j = policy.shape().action_size;
  if (env.spaces().observation.size() != s || env.spaces().action.size() != j)
    throw std::invalid_argument("runEpisode: the policy's shape does not match the env (" +
                                env.describe() + ")");
  core::Episode e;
  e.observations.resize(s, steps);
  e.actions.resize(j, steps);
  e.rewards.resize(steps);
  Eigen::VectorXd x = env.reset(reset_seed);
  int t = 0;
  for (; t < steps; ++t) {
    const Eigen::VectorXd a = actions == Actions::Mean ? policy.mean(x) : policy.sample(x, rng);
    e.observations.col(t) = x;
    e.actions.col(t) = a;
    const env::StepResult r = env.step(a);
    e.rewards(t) = r.reward;
    x = r.observation;
    if (r.end == env::StepEnd::Fault) {
      e.faulted = true;
      ++t;
      break;
    }
  }
  if (t < steps) {
    e.observations.conservativeResize(s, t);
    e.actions.conservativeResize(j, t);
    e.rewards.conservativeResize(t);
  }
  if (e.faulted) e.rewards.setZero();  // a faulted episode is worth 0 (rollout.hpp)
  return e;
}

double EpisodeValues::mean() const {
  return core::mean(values);
}

EpisodeValues runEpisodes(env::Env& env, const policy::GaussianPolicy& policy, int episodes,
                          int steps, core::Rng& rng, Actions actions) {
  EpisodeValues out;
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t reset_seed = rng();
    const core::Episode ep = runEpisode(env, policy, steps, reset_seed, rng, actions);
    out.values.push_back(ep.meanReward());
    out.env_steps += static_cast<std::uint64_t>(ep.length());
    out.faulted += ep.faulted ? 1 : 0;
  }
  return out;
}

}  // namespace crawler::learn
