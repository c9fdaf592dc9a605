#include "crawler/learn/rollout.hpp"

#include "crawler/core/stats.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace crawler::learn {

namespace {

// The one episode loop. `act(x, t)` gives the action in observation x at decision t;
// `after(x, t, a, reward)` is called after each step.
template <class Act, class After>
core::Episode episodeLoop(env::Env& env, const policy::PolicyShape& shape, int steps,
                          std::uint64_t reset_seed, Act&& act, After&& after) {
  const int s = shape.observation_size, j = shape.action_size;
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
    const Eigen::VectorXd a = act(x, t);
    e.observations.col(t) = x;
    e.actions.col(t) = a;
    const env::StepResult r = env.step(a);
    e.rewards(t) = r.reward;
    after(x, t, a, r.reward);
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

}  // namespace

core::Episode runEpisode(env::Env& env, const policy::Policy& policy, int steps,
                         std::uint64_t reset_seed, core::Rng& rng, Actions actions) {
  return episodeLoop(
      env, policy.shape(), steps, reset_seed,
      [&](const Eigen::VectorXd& x, int t) {
        return actions == Actions::Mean ? policy.meanAt(x, t) : policy.sampleAt(x, t, rng);
      },
      [](const Eigen::VectorXd&, int, const Eigen::VectorXd&, double) {});
}

core::Episode runRequest(env::Env& env, const policy::PolicyShape& shape,
                         const EpisodeRequest& request, std::uint64_t reset_seed, core::Rng& rng) {
  if (!request.after_step)
    return runEpisode(env, *shape.make(request.parameters), request.steps, reset_seed, rng);
  // An online learner: the acting policy changes after every step.
  std::unique_ptr<policy::Policy> current = shape.make(request.parameters);
  return episodeLoop(
      env, shape, request.steps, reset_seed,
      [&](const Eigen::VectorXd& x, int t) { return current->sampleAt(x, t, rng); },
      [&](const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a, double reward) {
        current = shape.make(request.after_step(x, t, a, reward));
      });
}

double EpisodeValues::mean() const {
  return core::mean(values);
}

EpisodeSeeds drawEpisodeSeeds(core::Rng& rng) {
  EpisodeSeeds s;
  s.reset = rng();
  s.actions = rng();
  return s;
}

std::vector<EpisodeSeeds> drawEpisodeSeeds(core::Rng& rng, int episodes) {
  std::vector<EpisodeSeeds> seeds;
  seeds.reserve(static_cast<std::size_t>(std::max(episodes, 0)));
  for (int k = 0; k < episodes; ++k) seeds.push_back(drawEpisodeSeeds(rng));
  return seeds;
}

EpisodeValues runEpisodes(EnvPool& pool, const policy::Policy& policy, int episodes, int steps,
                          core::Rng& rng, Actions actions) {
  const std::vector<EpisodeSeeds> seeds = drawEpisodeSeeds(rng, episodes);
  struct One {
    double value = 0.0;
    int length = 0;
    bool faulted = false;
  };
  std::vector<One> runs(seeds.size());
  pool.forEach(seeds.size(), [&](env::Env& env, std::size_t k) {
    core::Rng action_rng(seeds[k].actions);
    const core::Episode ep = runEpisode(env, policy, steps, seeds[k].reset, action_rng, actions);
    runs[k] = {ep.meanReward(), ep.length(), ep.faulted};
  });
  EpisodeValues out;
  for (const One& r : runs) {
    out.values.push_back(r.value);
    out.env_steps += static_cast<std::uint64_t>(r.length);
    out.faulted += r.faulted ? 1 : 0;
  }
  return out;
}

EpisodeValues runEpisodes(env::Env& env, const policy::Policy& policy, int episodes, int steps,
                          core::Rng& rng, Actions actions) {
  EnvPool serial(env);
  return runEpisodes(serial, policy, episodes, steps, rng, actions);
}

}  // namespace crawler::learn
