// CrawlerEnv: a URDF robot in Bullet behind the Env interface (paper 4.1-4.2, generalised).
//
// observation (S = J + T): actuated joint positions normalised to [0,1] by their limits, then the
//   touch bits (0/1) of the touch sensors, in RobotModel order.
// action (J): servo targets in [0,1], mapped linearly onto [lower, upper] of each joint; for a
//   velocity-driven joint (continuous, RobotModel rules) onto the speed [-velocity, +velocity].
//   `action_range` f < 1 narrows a position servo's span to [rest - f (rest - lower),
//   rest + f (upper - rest)] around its rest target (a leg declared continuous, [-pi, pi],
//   commanded near the pose the URDF draws); "reached" is then judged on that span.
// step: the servos drive toward the targets and physics runs until every position-driven joint
//   is within `target_tolerance` of its target (Reached; velocity-driven joints keep turning,
//   so a robot of wheels only steps until a touch change or the timeout), or a touch bit changes
//   and stays changed for `touch_debounce` substeps (TouchChanged; not with step_end "reached",
//   where touch bits are observed but end nothing), or `step_timeout` of sim time
//   passes (Timeout), or the state turns non-finite or runaway (Fault: base speed or spin over
//   `fault_speed`, or a joint over max(fault_speed, fault_joint_factor x its URDF velocity);
//   lastFault() says which), or the root link tilts more than `max_tilt` degrees away from its
//   settled orientation's up (Fell: the robot fell over; off at the default 180).
// reward (`reward`): Displacement (default) = forward travel of the body (root link origin,
//   along world +x, or the ground-plane direction `heading` degrees counterclockwise from it:
//   forwardTravel) over the step in cm, so an episode's summed reward is its net progress and its
//   mean reward is progress per decision [cm/step]; Speed = the paper's "speed of the body at
//   each step", 100 dx / max(dt, min_reward_duration) [cm/s]. Speed is exploitable here: a
//   policy can collect fast short forward steps and slow long backward ones, so a high mean
//   speed can go with backward travel (a gait found by search scored +25 cm/s while moving
//   -24 cm in 80 steps). Displacement cannot be gamed that way. Reach (fixed-base arms) = how
//   much closer `reach_link`'s frame origin is to the target (reach_x, reach_y, reach_z) at the
//   end of the step than at the start of the episode, in cm, and 0 when it is not closer:
//   100 max(0, d_start - d). Never negative, so a faulted episode (worth 0) is never better
//   than holding still; the reach error after a step is d_start - reward / 100. A Fell step's
//   reward is 0, as a Fault step's, and runEpisode ends its episode and zeroes it (episode.hpp):
//   the displacement reward pays a dive or a tumble onto the back as progress, and `max_tilt`
//   is how a legged robot is told that falling over is not walking.
// reset: a fresh Bullet world every episode (bit-exact replays), the robot in its rest pose
//   (every actuated joint at 0, clamped into its limits: the URDF as drawn), its lowest
//   collision point `drop_height` above the ground, settled once (at construction) for
//   `settle_time` with the servos holding the rest pose; each reset rebuilds the world at that
//   settled pose with zero velocities. CrawlerEnv is deterministic: the seed of reset()
//   changes nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "crawler/core/fields.hpp"
#include "crawler/env/env.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::env {

enum class RewardKind { Displacement, Speed, Reach };

// A field list (core/fields.hpp): the experiment config's "env" object, config.json and the
// Python module's CrawlerEnv(**config) all take their keys from fields().
struct CrawlerEnvConfig : core::FieldList {
  RewardKind reward = RewardKind::Displacement;
  bool touch_ends_step = true;        // step_end "touch" (the paper's) or "reached"
  double physics_hz = 240.0;          // fixed physics rate [Hz]
  int solver_iterations = 10;         // Bullet constraint solver iterations
  double gravity = 9.81;              // [m/s^2]
  double ground_friction = 1.0;       // multiplied with each link's lateral friction
  double target_tolerance = 0.02;     // fraction of each joint's range counted as "reached"
  double step_timeout = 1.0;          // longest step [s]
  int touch_debounce = 3;             // substeps a changed touch bit must persist
  double touch_distance = 0.002;      // contact points closer than this count as touch [m]
  double min_reward_duration = 0.05;  // Speed reward: floor of the denominator [s]
  double settle_time = 0.5;           // settling once at construction [s]
  double drop_height = 0.002;         // gap under the lowest collider at reset [m]
  double servo_gain = 20.0;           // servo speed command per rad of error [1/s]
  double fault_speed = 50.0;          // base speed or spin above this [m/s, rad/s]: blow-up
  double fault_joint_factor = 4.0;    // a joint faster than max(fault_speed, this x its URDF
                                      // velocity limit): blow-up
  std::string reach_link;             // Reach reward: the URDF link (or merged frame) that reaches
  double reach_x = 0.0, reach_y = 0.0, reach_z = 0.0;  // Reach reward: the target in world [m]
  double action_range = 1.0;  // position servos span this fraction of their range around rest
  double heading = 0.0;  // forward direction: degrees counterclockwise from world +x (ground plane)
  double max_tilt = 180.0;  // the root tilting more than this from its settled up ends the
                            // episode (Fell) [degrees]; 180: never
  void validate() const;              // throws std::invalid_argument naming the field
  void fields(core::FieldVisitor& v) override;
  void validateMore() const override { validate(); }
};

// The forward part of a body displacement [m]: along world +x turned `heading_degrees`
// counterclockwise about +z (heading 0: exactly moved.x()).
double forwardTravel(const Eigen::Vector3d& moved, double heading_degrees);

// Pose of every link frame (URDF link frame, not the inertial one) in world coordinates,
// indexed like RobotModel::links(). The renderer draws from this.
using LinkPoses = std::vector<Eigen::Isometry3d>;

class CrawlerEnv : public Env {
 public:
  CrawlerEnv(std::shared_ptr<const robot::RobotModel> model, CrawlerEnvConfig config = {});
  ~CrawlerEnv() override;
  CrawlerEnv(const CrawlerEnv&) = delete;
  CrawlerEnv& operator=(const CrawlerEnv&) = delete;

  const Spaces& spaces() const override { return spaces_; }
  Eigen::VectorXd reset(std::uint64_t seed) override;
  StepResult step(const Eigen::VectorXd& action) override;
  std::uint64_t totalSteps() const override { return total_steps_; }
  std::uint64_t totalSubsteps() const override { return total_substeps_; }
  std::string describe() const override;
  std::string rewardUnit() const override;

  // For rendering and tests: called after every physics substep of step() when set.
  void setSubstepObserver(std::function<void(double sim_time)> observer);
  LinkPoses linkPoses() const;
  std::string lastFault() const override;
  // reward reach: reach_link's distance to the target now [m] (only with that reward)
  double reachDistance() const;
  Eigen::Vector3d bodyPosition() const;        // root link origin in world [m]
  Eigen::VectorXd jointPositions() const;      // actuated joints [rad or m] (J)
  double simTime() const;                      // since reset [s]
  // What step() commands each actuated joint for `action` (clamped into [0, 1] first, as step
  // does): a target position [rad or m] for a position servo, a speed [rad/s or m/s] for a
  // velocity servo (J).
  Eigen::VectorXd servoCommands(const Eigen::VectorXd& action) const;
  // The action that commands the rest targets the robot settled at (J).
  Eigen::VectorXd restAction() const;
  // The root link's pose after the construction's settling: every reset starts from it.
  Eigen::Isometry3d settledBasePose() const;
  const robot::RobotModel& model() const { return *model_; }
  const CrawlerEnvConfig& config() const { return config_; }

 private:
  struct Impl;
  std::shared_ptr<const robot::RobotModel> model_;
  CrawlerEnvConfig config_;
  Spaces spaces_;
  std::unique_ptr<Impl> impl_;
  std::uint64_t total_steps_ = 0, total_substeps_ = 0;
};

}  // namespace crawler::env
