#include "crawler/env/episode.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace crawler::env {

EpisodeRun runEpisode(Env& env, Controller& controller, int steps, std::uint64_t reset_seed,
                      EpisodeObserver* observer) {
  if (steps < 0) throw std::invalid_argument("runEpisode: steps must be >= 0");
  const int s = env.spaces().observation.size(), j = env.spaces().action.size();
  EpisodeRun run;
  core::Episode& e = run.episode;
  // Storage for up to `steps` decisions, grown as they come: an observer-ended episode (the
  // render capture) may be given a large cap.
  int capacity = std::min(steps, 4096);
  e.observations.resize(s, capacity);
  e.actions.resize(j, capacity);
  e.rewards.resize(capacity);
  Eigen::VectorXd x = env.reset(reset_seed);
  controller.restart();
  if (observer) observer->started(x);
  int t = 0;
  while (t < steps) {
    Eigen::VectorXd a = controller.act(x, t);
    if (a.size() != j)
      throw std::invalid_argument("runEpisode: an action of size " + std::to_string(a.size()) +
                                  " for an env with " + std::to_string(j) + " actions (" +
                                  env.describe() + ")");
    if (t == capacity) {
      capacity = static_cast<int>(std::min<long long>(steps, 2LL * capacity));
      e.observations.conservativeResize(s, capacity);
      e.actions.conservativeResize(j, capacity);
      e.rewards.conservativeResize(capacity);
    }
    e.observations.col(t) = x;
    e.actions.col(t) = a;
    const StepResult r = env.step(a);
    e.rewards(t) = r.reward;
    run.sim_seconds += r.sim_seconds;
    run.last_end = r.end;
    controller.observe(x, t, a, r);
    ++t;
    const bool go_on = observer ? observer->stepped(t - 1, x, a, r) : true;
    if (r.end == StepEnd::Fault) {
      e.faulted = true;
      break;
    }
    if (r.end == StepEnd::Fell) {
      e.fell = true;
      break;
    }
    if (!go_on) break;
    x = r.observation;
  }
  if (t < capacity) {
    e.observations.conservativeResize(s, t);
    e.actions.conservativeResize(j, t);
    e.rewards.conservativeResize(t);
  }
  // worth 0 (the rules above); a fall is always the last step
  if (e.faulted || e.fell) e.rewards.setZero();
  return run;
}

SequenceController::SequenceController(Eigen::MatrixXd actions) : actions_(std::move(actions)) {
  if (actions_.cols() == 0) throw std::invalid_argument("SequenceController: no actions");
}

Eigen::VectorXd SequenceController::act(const Eigen::VectorXd&, int t) {
  return actions_.col(std::min<Eigen::Index>(t, actions_.cols() - 1));
}

}  // namespace crawler::env
