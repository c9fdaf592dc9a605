// KeyframeGait: a hand-made periodic controller that drives any Env through step() alone.
// It holds keyframe k's action until the step ends Reached (the commanded targets reached: the
// same as the keyframe unless noise was added to it), or the observation shows every actuated
// joint within `tolerance` of it, or the step timed out; then moves to keyframe k+1, cyclically.
// A step ended by a touch change repeats the keyframe.
// It is the reference line learned gaits are compared with, and the physics tests' gait. It is a
// Controller of the one episode loop (env/episode.hpp).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/env/env.hpp"
#include "crawler/env/episode.hpp"

namespace crawler::env {

class KeyframeGait final : public Controller {
 public:
  // keyframes: actions in the Env's action box, all of one size.
  explicit KeyframeGait(std::vector<Eigen::VectorXd> keyframes, double tolerance = 0.03);
  // A gait file: a header line `robot NAME` (the <robot name> of the URDF it is for), then one
  // keyframe per line, J numbers in [0,1]; '#' starts a comment. Throws std::invalid_argument
  // naming the file and the line.
  static KeyframeGait load(const std::string& path);

  const std::vector<Eigen::VectorXd>& keyframes() const { return keyframes_; }
  // The robot a gait file is for ("" for a gait made in code).
  const std::string& robot() const { return robot_; }
  // Throws std::invalid_argument naming `gait_path` unless this gait is for robot `name` (when
  // the gait names one) with `action_size` actuated joints; `urdf` is said in the message.
  void checkRobot(const std::string& name, int action_size, const std::string& gait_path,
                  const std::string& urdf) const;
  KeyframeGait mirrored() const;  // the keyframes in reverse order
  void restart() override { phase_ = 0; }
  Eigen::VectorXd action() const { return keyframes_[phase_]; }
  // Advances the phase from the result of the step that took action().
  void advance(const StepResult& result);
  // Controller: action() whatever the observation; advance() after each step.
  Eigen::VectorXd act(const Eigen::VectorXd&, int) override { return action(); }
  void observe(const Eigen::VectorXd&, int, const Eigen::VectorXd&, const StepResult& result) override {
    advance(result);
  }

 private:
  std::vector<Eigen::VectorXd> keyframes_;
  std::string robot_;
  double tolerance_;
  std::size_t phase_ = 0;
};

struct GaitRun {
  double mean_reward = 0.0;  // per step, the Env's reward unit
  int steps = 0;
  double sim_seconds = 0.0;
  bool faulted = false;  // ended early by a physics fault (after `steps` steps)
};

// The mean reward per step of an episode summed in step order (Episode::meanReward lets Eigen
// choose the order): gait values have always been summed so, which keeps the committed
// reference lines bit for bit.
double inOrderMean(const core::Episode& e);

// Runs `steps` decisions of the gait from reset(seed) (runEpisode: a faulted run is worth 0).
// `observer` sees each step (`crawler gait --trace`).
GaitRun runGait(Env& env, KeyframeGait gait, int steps, std::uint64_t seed = 0,
                EpisodeObserver* observer = nullptr);

}  // namespace crawler::env
