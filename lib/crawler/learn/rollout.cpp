#include "crawler/learn/rollout.hpp"

#include "crawler/core/stats.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace crawler::learn {

namespace {

void checkShape(const env::Env& env, const policy::PolicyShape& shape) {
  if (env.spaces().observation.size() != shape.observation_size ||
      env.spaces().action.size() != shape.action_size)
    throw std::invalid_argument("runEpisode: the policy's shape does not match the env (" +
                                env.describe() + ")");
}

// An online learner (SGA): the acting policy changes after every step.
class OnlineController final : public env::Controller {
 public:
  OnlineController(const policy::PolicyShape& shape, const EpisodeRequest& request, core::Rng& rng)
      : shape_(shape), request_(request), rng_(rng), current_(shape.make(request.parameters)) {}
  Eigen::VectorXd act(const Eigen::VectorXd& x, int t) override { return current_->sampleAt(x, t, rng_); }
  void observe(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a,
               const env::StepResult& r) override {
    current_ = shape_.make(request_.after_step(x, t, a, r.reward));
  }

 private:
  const policy::PolicyShape& shape_;
  const EpisodeRequest& request_;
  core::Rng& rng_;
  std::unique_ptr<policy::Policy> current_;
};

}  // namespace

PolicyController::PolicyController(const policy::Policy& policy, core::Rng& rng, Actions actions)
    : policy_(policy), rng_(rng), actions_(actions) {}

Eigen::VectorXd PolicyController::act(const Eigen::VectorXd& x, int t) {
  return actions_ == Actions::Mean ? policy_.meanAt(x, t) : policy_.sampleAt(x, t, rng_);
}

core::Episode runEpisode(env::Env& env, const policy::Policy& policy, int steps,
                         std::uint64_t reset_seed, core::Rng& rng, Actions actions) {
  checkShape(env, policy.shape());
  PolicyController c(policy, rng, actions);
  return env::runEpisode(env, c, steps, reset_seed).episode;
}

core::Episode runRequest(env::Env& env, const policy::PolicyShape& shape,
                         const EpisodeRequest& request, std::uint64_t reset_seed, core::Rng& rng) {
  if (!request.after_step)
    return runEpisode(env, *shape.make(request.parameters), request.steps, reset_seed, rng);
  checkShape(env, shape);
  OnlineController c(shape, request, rng);
  return env::runEpisode(env, c, request.steps, reset_seed).episode;
}

EpisodeOutcome outcomeOf(const core::Episode& episode) {
  return {episode.meanReward(), episode.length(), episode.faulted, episode.fell};
}

EpisodeValues tally(const std::vector<EpisodeOutcome>& outcomes) {
  EpisodeValues out;
  for (const EpisodeOutcome& r : outcomes) {
    out.values.push_back(r.value);
    out.env_steps += static_cast<std::uint64_t>(r.length);
    out.faulted += r.faulted ? 1 : 0;
    out.fell += r.fell ? 1 : 0;
  }
  return out;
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
  std::vector<EpisodeOutcome> runs(seeds.size());
  pool.forEach(seeds.size(), [&](env::Env& env, std::size_t k) {
    core::Rng action_rng(seeds[k].actions);
    runs[k] = outcomeOf(runEpisode(env, policy, steps, seeds[k].reset, action_rng, actions));
  });
  return tally(runs);
}

EpisodeValues runEpisodes(env::Env& env, const policy::Policy& policy, int episodes, int steps,
                          core::Rng& rng, Actions actions) {
  EnvPool serial(env);
  return runEpisodes(serial, policy, episodes, steps, rng, actions);
}

}  // namespace crawler::learn
