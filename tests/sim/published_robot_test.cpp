// The simulator on the conventions of published robots (RobotModel's rules): a fixed base
// stays put under gravity, a continuous joint is a velocity servo that turns past half a
// revolution, a mimic joint follows its leader, and faults are judged per quantity against the
// robot's own velocity limits. Small URDFs of our own, inline.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "crawler/env/crawler_env.hpp"
#include "crawler/sim/world.hpp"

namespace crawler::sim {
namespace {

const char* kArm = R"(<robot name="arm">
  <link name="world"/>
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <joint name="fix" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 0.5"/></joint>
  <link name="upper"><inertial><origin xyz="0 0 0.2"/><mass value="0.5"/><inertia ixx="0.005" iyy="0.005" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.2"/><geometry><box size="0.04 0.04 0.4"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.05"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="2"/></joint>
  <link name="finger_a"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="grip" type="revolute"><parent link="upper"/><child link="finger_a"/><origin xyz="0 0 0.4"/><axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="2"/></joint>
  <link name="finger_b"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="grip_mirror" type="revolute"><parent link="upper"/><child link="finger_b"/><origin xyz="0 0 0.4"/><axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="2"/><mimic joint="grip" multiplier="-1" offset="0.1"/></joint>
  <link name="wheel"><inertial><mass value="0.2"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision></link>
  <joint name="spin" type="continuous"><parent link="base"/><child link="wheel"/><origin xyz="0.15 0 0"/><axis xyz="1 0 0"/>
    <limit effort="5" velocity="100"/></joint>
</robot>)";

Eigen::VectorXd vec(double a, double b, double c) {
  Eigen::VectorXd v(3);
  v << a, b, c;
  return v;
}

TEST(PublishedRobotSim, AFixedBaseArmStaysPutAndItsServosStillWork) {
  const robot::RobotModel m = robot::loadUrdfString(kArm);
  ASSERT_TRUE(m.fixedBase());
  ASSERT_EQ(m.actionSize(), 3);  // shoulder, grip, spin; grip_mirror follows grip
  World w(m, WorldConfig{});
  const Eigen::Vector3d start = w.basePosition();
  w.setServoTargets(vec(1.0, 0.3, 0.0));
  for (int k = 0; k < 480; ++k) w.step();  // 2 s under gravity
  EXPECT_LT((w.basePosition() - start).norm(), 1e-9) << "a fixed base moved";
  const Eigen::VectorXd q = w.jointPositions();
  EXPECT_NEAR(q[0], 1.0, 0.05) << "the shoulder holds its target against gravity";
  EXPECT_NEAR(q[1], 0.3, 0.02);
}

TEST(PublishedRobotSim, AMimicJointFollowsItsLeader) {
  const robot::RobotModel m = robot::loadUrdfString(kArm);
  World w(m, WorldConfig{});
  w.setServoTargets(vec(0.0, 0.4, 0.0));
  for (int k = 0; k < 480; ++k) w.step();
  const auto poses = w.linkPoses();
  // finger_b's rotation about x relative to `upper` is -1 x 0.4 + 0.1 = -0.3 rad
  const auto& links = m.links();
  int upper = m.linkIndex("upper"), b = m.linkIndex("finger_b");
  ASSERT_GE(upper, 0);
  ASSERT_GE(b, 0);
  (void)links;
  const Eigen::Matrix3d rel = poses[static_cast<std::size_t>(upper)].linear().transpose() *
                              poses[static_cast<std::size_t>(b)].linear();
  EXPECT_NEAR(std::atan2(rel(2, 1), rel(1, 1)), -0.3, 0.02);
}

TEST(PublishedRobotSim, AContinuousJointIsAVelocityServoThatTurnsOnAndOn) {
  const robot::RobotModel m = robot::loadUrdfString(kArm);
  const auto& spin = m.joints()[static_cast<std::size_t>(m.actuatedJoints()[2])];
  ASSERT_EQ(spin.drive, robot::Joint::Drive::Velocity);
  World w(m, WorldConfig{});
  w.setServoTargets(vec(0.0, 0.0, 6.0));  // 6 rad/s
  double turned = 0.0;
  for (int k = 0; k < 480; ++k) {
    w.step();
    turned += w.jointVelocities()[2] * w.timeStep();
  }
  EXPECT_NEAR(w.jointVelocities()[2], 6.0, 0.1);
  EXPECT_GT(turned, 10.0) << "a wheel must turn past half a revolution (pi)";
  w.setServoTargets(vec(0.0, 0.0, 1e6));  // clamped to the URDF velocity, 100 rad/s
  for (int k = 0; k < 240; ++k) w.step();
  EXPECT_NEAR(w.jointVelocities()[2], 100.0, 2.0);
  // 100 rad/s is the wheel's own limit: no fault at fault_speed 50, factor 4
  EXPECT_EQ(w.fault(50.0, 4.0), "");
  // judged against a lower limit, the message names the joint and the limit
  const std::string why = w.fault(50.0, 0.5);
  EXPECT_NE(why.find("joint 'spin' at"), std::string::npos) << why;
  EXPECT_NE(why.find("over the limit of 50"), std::string::npos) << why;
}

TEST(PublishedRobotSim, AFixedBaseRobotRunsInTheEnvWithoutFaults) {
  auto m = std::make_shared<const robot::RobotModel>(robot::loadUrdfString(kArm));
  env::CrawlerEnv e(m);
  e.reset(0);
  const Eigen::Vector3d start = e.bodyPosition();
  // the root is `world`, at the world origin; the arm's base where the URDF puts it
  EXPECT_LT(start.norm(), 1e-9);
  EXPECT_NEAR(e.linkPoses()[static_cast<std::size_t>(m->linkIndex("base"))].translation().z(), 0.5,
              1e-9);
  for (int k = 0; k < 10; ++k) {
    const env::StepResult r = e.step(vec(k % 2 ? 0.9 : 0.1, 0.5, 1.0));
    EXPECT_NE(r.end, env::StepEnd::Fault) << e.lastFault();
  }
  EXPECT_LT((e.bodyPosition() - start).norm(), 1e-9);
}

TEST(PublishedRobotSim, TheReachRewardIsHowMuchCloserTheLinkGot) {
  auto m = std::make_shared<const robot::RobotModel>(robot::loadUrdfString(kArm));
  env::CrawlerEnvConfig c;
  c.reward = env::RewardKind::Reach;
  c.reach_link = "finger_a";  // 0.4 m up the upper arm: (0.4 sin q, 0, 0.95 - 0.4 (1 - cos q))
  c.reach_x = 0.4 * std::sin(1.0);
  c.reach_z = 0.55 + 0.4 * std::cos(1.0);
  env::CrawlerEnv e(m, c);
  e.reset(0);
  const double start = e.reachDistance();
  EXPECT_NEAR(start, std::hypot(c.reach_x, 0.95 - c.reach_z), 0.01) << "the rest pose's distance";
  // the shoulder to +1 rad: action (1 + 1.5) / 3 on [-1.5, 1.5]; the gripper and wheel still
  const env::StepResult to = e.step(vec((1.0 + 1.5) / 3.0, 0.5, 0.5));
  EXPECT_GT(to.reward, 0.9 * 100.0 * start) << "the link reached the target";
  EXPECT_NEAR(to.reward, 100.0 * (start - e.reachDistance()), 1e-9);
  EXPECT_EQ(e.rewardUnit(), "cm/step");
  e.reset(0);
  const env::StepResult away = e.step(vec((-1.0 + 1.5) / 3.0, 0.5, 0.5));
  EXPECT_EQ(away.reward, 0.0) << "further away than at the start earns nothing, as a fault";
  c.reach_link = "no_such_link";
  EXPECT_THROW(env::CrawlerEnv(m, c), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::sim
