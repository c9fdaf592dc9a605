// Capturing an episode for pictures: the link poses of a CrawlerEnv at a fixed simulated-time
// rate while a Controller acts (the one episode loop, env/episode.hpp, with the capture as its
// observer and CrawlerEnv's substep observer), and one gait cycle picked from the captured
// joint trajectory. `crawler render` and a program of one's own draw these frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "crawler/env/crawler_env.hpp"
#include "crawler/env/episode.hpp"

namespace crawler::env {

struct CapturedFrame {
  double t = 0.0;  // since the first frame [s]
  LinkPoses poses;
  Eigen::VectorXd q;  // actuated joint positions (J)
  Eigen::Vector3d body = Eigen::Vector3d::Zero();
};

struct Capture {
  std::vector<CapturedFrame> frames;  // frame 0 at the reset, then one every 1/fps s
  int steps = 0;                      // decisions taken
  bool faulted = false;               // the physics faulted (frames up to it are kept)
  bool fell = false;                  // the robot fell over (max_tilt; frames up to it are kept)
};

// Resets `env` with `seed` and steps it with `controller` until `frames` frames are captured
// at `fps` frames per simulated second (frames >= 1: one frame takes no step), or the physics
// faults, or the robot falls over (the env's max_tilt). Throws std::invalid_argument for
// frames < 1 or fps <= 0.
Capture captureEpisode(CrawlerEnv& env, Controller& controller, int frames, double fps,
                       std::uint64_t seed);

// Cycle: a clear period; Rough: a weak one (a sampled gait repeats only roughly); Still: the
// joints stop moving; Aperiodic: no period.
enum class Motion { Cycle, Rough, Still, Aperiodic };
inline constexpr double kAperiodicWindow = 1.5;  // [s] shown when there is no period

// Indices of `k` frames spanning one gait cycle, from the last full cycle of the joint
// trajectory. The period is the first clear minimum (d < 0.2) of the mean squared difference
// d(L) = mean_t |q(t+L) - q(t)|^2 / 2J (joints scaled to unit variance; ~1 for unrelated
// poses) after d has risen above 0.5, searched past the first third (the start-up transient);
// failing that the deepest minimum below 0.6 (Rough). Still: `k` frames over the whole run;
// Aperiodic: over the last kAperiodicWindow seconds.
std::vector<std::size_t> pickCycle(const std::vector<CapturedFrame>& f, int k, double* period_s,
                                   Motion* motion);

}  // namespace crawler::env
