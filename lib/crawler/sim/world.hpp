// World: a Bullet multibody world built from a RobotModel — a btMultiBody (floating, or fixed
// to the world when RobotModel::fixedBase()), a static ground plane, joint-limit constraints,
// one speed-bounded servo per actuated joint (a position servo, or for Joint::Drive::Velocity
// joints a velocity servo whose target is a speed [rad/s]) and one position servo per mimic
// joint that tracks multiplier x leader + offset. Mutable simulation state; the RobotModel it reads
// stays immutable.
//
// Conversion follows Bullet's own URDF importer: each Bullet link frame is the URDF link's
// principal inertial frame; joint pivots and axes are expressed from the joint origins.
// Everything below this header is Bullet; the header itself exposes Eigen only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "crawler/robot/robot_model.hpp"

namespace crawler::sim {

struct WorldConfig {
  double physics_hz = 240.0;      // fixed step rate [Hz]
  int solver_iterations = 10;     // constraint solver iterations
  double gravity = 9.81;          // [m/s^2], along -z
  double ground_friction = 1.0;   // Bullet multiplies it with each link's friction
  double default_friction = 0.5;  // links without <contact><lateral_friction> (Bullet's default)
  double servo_gain = 20.0;       // commanded joint speed per unit of position error [1/s]
  double touch_distance = 0.002;  // contact points closer than this are touch [m]
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();  // root link frame at build
};

class World {
 public:
  // Builds the world at rest with the actuated joints at `joint_positions` (J; empty = all
  // zero, clamped into the limits) and the root link frame at config.base_pose.
  World(const robot::RobotModel& model, const WorldConfig& config,
        const Eigen::VectorXd& joint_positions = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Servo targets for the actuated joints (J): positions [rad or m] clamped into the limits, or
  // for velocity-driven joints speeds [rad/s or m/s] clamped into [-velocity, velocity].
  void setServoTargets(const Eigen::VectorXd& targets);
  // One fixed physics step: servo commands updated from the current state, then Bullet.
  void step();
  // The bare Bullet step, with the servo commands left as they are (for benchmarks).
  void stepBulletOnly();

  double timeStep() const { return 1.0 / config_.physics_hz; }
  double time() const { return time_; }  // simulated since build [s]
  long substeps() const { return substeps_; }

  Eigen::VectorXd jointPositions() const;           // actuated joints (J)
  void jointPositions(Eigen::VectorXd& out) const;  // the same, into `out` (no allocation)
  Eigen::VectorXd jointVelocities() const;          // actuated joints (J)
  // Whether a sensor's link is within touch_distance of the ground, from the contact manifolds
  // of the last substep's collision detection (none before the first substep: false).
  bool touching(int sensor) const;                  // sensor indexes RobotModel::touchSensors()
  std::vector<bool> touches() const;
  // The same, from a collision query of each sensor's link against the ground as they stand now
  // (btCollisionWorld::contactPairTest, which leaves the world's manifolds as they are): the
  // touch bits of a world not yet stepped, as a reset starts one.
  std::vector<bool> touchesNow() const;
  // URDF link frames in world, indexed like RobotModel::links().
  std::vector<Eigen::Isometry3d> linkPoses() const;
  Eigen::Vector3d basePosition() const;  // root link origin [m]
  Eigen::Isometry3d basePose() const;    // root link frame
  Eigen::Vector3d baseVelocity() const;  // root COM linear velocity [m/s]
  double maxLinkSpeed() const;           // bound: base speed + spin + fastest joint [m/s, rad/s]
  bool finite() const;                   // every position and velocity finite
  // Why the state is a blow-up, or "" when it is not: non-finite; base speed [m/s] or spin
  // [rad/s] above `base_limit`; a joint faster than max(base_limit, joint_factor x its URDF
  // velocity limit). One line naming the quantity and the limit. Each quantity is judged alone,
  // so a robot whose wheels may turn at 100 rad/s is not a blow-up at 60.
  std::string fault(double base_limit, double joint_factor) const;

 private:
  struct Impl;
  const robot::RobotModel& model_;
  WorldConfig config_;
  std::unique_ptr<Impl> impl_;
  double time_ = 0.0;
  long substeps_ = 0;
};

}  // namespace crawler::sim
