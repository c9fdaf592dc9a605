// The one episode loop of the project. A Controller chooses the actions (a policy, a keyframe
// gait, a replayed sequence, an online learner); runEpisode resets the Env, takes up to `steps`
// decisions and records them as a core::Episode; an EpisodeObserver sees every step as it
// happens (`crawler gait --trace`, the render capture) and may end the episode early.
//
// The fault rule, here and nowhere else: a step that ends in StepEnd::Fault ends the episode;
// the faulting step is kept (its action was taken), Episode::faulted is set and every reward of
// the episode is set to 0, whatever its steps earned before the physics blew up (exploding
// physics throws the body about, which would otherwise read as fast crawling). The observer sees
// the rewards as the steps earned them.
//
// The fall rule, likewise: a step that ends in StepEnd::Fell (the robot fell over: CrawlerEnv's
// max_tilt) ends the episode, kept, and every reward of it is set to 0, for the same reason: the
// displacement reward reads a dive or a tumble onto the back as progress, and without this rule
// a learner on a legged robot finds that first. A fall is not a fault: Episode::fell is set,
// Episode::faulted stays false and the fault rule (learn/fault_rule.hpp) does not count it.
//
// Every learner, evaluation, gait run, search objective, render and Python rollout goes
// through runEpisode; the seed layout of many episodes is learn/rollout.hpp's.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/env/env.hpp"

namespace crawler::env {

class Controller {
 public:
  virtual ~Controller() = default;
  // Called by runEpisode after the Env's reset, before decision 0.
  virtual void restart() {}
  // The action for decision t in `observation`.
  virtual Eigen::VectorXd act(const Eigen::VectorXd& observation, int t) = 0;
  // Called after decision t: `observation` is the one it was taken in, `result` what the step
  // gave (before the fault rule's zeroing).
  virtual void observe(const Eigen::VectorXd& observation, int t, const Eigen::VectorXd& action,
                       const StepResult& result) {
    (void)observation, (void)t, (void)action, (void)result;
  }
};

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // After the reset, with the first observation.
  virtual void started(const Eigen::VectorXd& observation) { (void)observation; }
  // After decision t (taken in `observation`); false ends the episode after this step (not a
  // fault: the rewards stay).
  virtual bool stepped(int t, const Eigen::VectorXd& observation, const Eigen::VectorXd& action,
                       const StepResult& result) {
    (void)t, (void)observation, (void)action, (void)result;
    return true;
  }
};

// What one episode gave beyond its record: its simulated duration.
struct EpisodeRun {
  core::Episode episode;
  double sim_seconds = 0.0;             // all its steps [s]
  StepEnd last_end = StepEnd::Reached;  // why its last step ended
};

// Resets `env` with `reset_seed`, restarts `controller` and takes up to `steps` decisions
// (steps >= 0), ending early on a Fault or a Fell (the rules above) or when the observer says so.
// Throws std::invalid_argument when an action's size is not the Env's action size.
EpisodeRun runEpisode(Env& env, Controller& controller, int steps, std::uint64_t reset_seed,
                      EpisodeObserver* observer = nullptr);

// A controller replaying fixed actions: column t of `actions` (J x n) at decision t (the last
// column after the end).
class SequenceController final : public Controller {
 public:
  explicit SequenceController(Eigen::MatrixXd actions);
  Eigen::VectorXd act(const Eigen::VectorXd& observation, int t) override;

 private:
  Eigen::MatrixXd actions_;
};

}  // namespace crawler::env
