#include "crawler/env/keyframe_gait.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "crawler/core/input_file.hpp"

namespace crawler::env {

KeyframeGait::KeyframeGait(std::vector<Eigen::VectorXd> keyframes, double tolerance)
    : keyframes_(std::move(keyframes)), tolerance_(tolerance) {
  if (keyframes_.empty()) throw std::invalid_argument("gait: no keyframes");
  for (const auto& k : keyframes_)
    if (k.size() != keyframes_[0].size() || !k.allFinite() || k.minCoeff() < 0.0 || k.maxCoeff() > 1.0)
      throw std::invalid_argument("gait: keyframes must have one size and values in [0,1]");
}

KeyframeGait KeyframeGait::load(const std::string& path) {
  std::istringstream in([&] {
    try {
      return core::readInputFile(path, 1u << 20);
    } catch (const core::InputFileError& e) {
      throw std::invalid_argument(path + ": gait file " + e.what());
    }
  }());
  std::vector<Eigen::VectorXd> frames;
  std::string robot, line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    std::istringstream fields(line);
    std::string word;
    if (std::istringstream(line) >> word && word == "robot") {
      std::string extra;
      fields >> word >> robot;
      if (robot.empty() || fields >> extra)
        throw std::invalid_argument(path + ": line " + std::to_string(line_no) +
                                    ": expected `robot NAME` (one name)");
      if (!frames.empty())
        throw std::invalid_argument(path + ": line " + std::to_string(line_no) +
                                    ": the `robot NAME` line must come before the keyframes");
      continue;
    }
    std::vector<double> v;
    double x;
    while (fields >> x) v.push_back(x);
    if (!fields.eof()) throw std::invalid_argument(path + ": line " + std::to_string(line_no) + ": not a number");
    if (v.empty()) continue;
    frames.push_back(Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  }
  if (robot.empty())
    throw std::invalid_argument(path + ": names no robot: its first line must be `robot NAME`, "
                                       "NAME the <robot name> of the URDF it is for");
  try {
    KeyframeGait g(std::move(frames));
    g.robot_ = robot;
    return g;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

void KeyframeGait::checkRobot(const std::string& name, int action_size,
                              const std::string& gait_path, const std::string& urdf) const {
  if (!robot_.empty() && robot_ != name)
    throw std::invalid_argument(gait_path + ": a gait for robot '" + robot_ + "', but " + urdf +
                                " is robot '" + name + "'");
  if (keyframes_[0].size() != action_size)
    throw std::invalid_argument(gait_path + ": keyframes have " +
                                std::to_string(keyframes_[0].size()) + " values, " + urdf +
                                " has " + std::to_string(action_size) + " actuated joints");
}

KeyframeGait KeyframeGait::mirrored() const {
  KeyframeGait m(std::vector<Eigen::VectorXd>(keyframes_.rbegin(), keyframes_.rend()), tolerance_);
  m.robot_ = robot_;
  return m;
}

void KeyframeGait::advance(const StepResult& result) {
  const Eigen::VectorXd& target = keyframes_[phase_];
  const bool at = (result.observation.head(target.size()) - target).cwiseAbs().maxCoeff() <= tolerance_;
  if (at || result.end == StepEnd::Reached || result.end == StepEnd::Timeout) phase_ = (phase_ + 1) % keyframes_.size();
}

double inOrderMean(const core::Episode& e) {
  double sum = 0.0;
  for (Eigen::Index t = 0; t < e.rewards.size(); ++t) sum += e.rewards(t);
  return e.rewards.size() > 0 ? sum / static_cast<double>(e.rewards.size()) : 0.0;
}

GaitRun runGait(Env& env, KeyframeGait gait, int steps, std::uint64_t seed,
                EpisodeObserver* observer) {
  if (gait.keyframes()[0].size() != env.spaces().action.size())
    throw std::invalid_argument("gait: keyframe size does not match the robot's action size " +
                                std::to_string(env.spaces().action.size()));
  const EpisodeRun r = runEpisode(env, gait, steps, seed, observer);
  GaitRun run;
  run.steps = r.episode.length();
  run.sim_seconds = r.sim_seconds;
  run.faulted = r.episode.faulted;
  run.mean_reward = inOrderMean(r.episode);
  return run;
}

}  // namespace crawler::env
