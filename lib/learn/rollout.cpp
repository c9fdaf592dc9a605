#include "learn/rollout.hpp"

#include <stdexcept>

namespace crawler::learn {

env::Episode runEpisode(env::Env& env, const policy::GaussianPolicy& policy, int steps,
                        std::uint64_t reset_seed, policy::Rng& rng) {
  const int s = policy.shape().observation_size, j = policy.shape().action_size;
  if (env.spaces().observation.size() != s || env.spaces().action.size() != j)
    throw std::invalid_argument("runEpisode: the policy's shape does not match the env (" +
                                env.describe() + ")");
  env::Episode e;
  e.observations.resize(s, steps);
  e.actions.resize(j, steps);
  e.rewards.resize(steps);
  Eigen::VectorXd x = env.reset(reset_seed);
  int t = 0;
  for (; t < steps; ++t) {
    const Eigen::VectorXd a = policy.sample(x, rng);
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
  return e;
}

}  // namespace crawler::learn
