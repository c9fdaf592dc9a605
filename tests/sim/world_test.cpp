#include "crawler/sim/world.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace crawler::sim {
namespace {

const robot::RobotModel& crawler() {
  static const robot::RobotModel m =
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf");
  return m;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

WorldConfig freeAir() {
  WorldConfig c;
  c.gravity = 0.0;
  c.base_pose.translation() = Eigen::Vector3d(0, 0, 1.0);
  return c;
}

TEST(World, LinkPosesFollowTheUrdfKinematics) {
  const auto& m = crawler();
  const Eigen::VectorXd q = vec({0.15, -0.5});
  World w(m, freeAir(), q);
  const auto poses = w.linkPoses();
  EXPECT_TRUE(w.basePosition().isApprox(Eigen::Vector3d(0, 0, 1.0), 1e-12));
  int a = 0;
  for (const auto& j : m.joints()) {
    Eigen::Isometry3d expected = poses[static_cast<std::size_t>(j.parent_link)] * j.origin;
    if (j.type != robot::JointType::Fixed) expected.rotate(Eigen::AngleAxisd(q[a++], j.axis));
    const auto& got = poses[static_cast<std::size_t>(j.child_link)];
    EXPECT_TRUE(got.matrix().isApprox(expected.matrix(), 1e-9)) << j.name;
  }
}

TEST(World, ServoReachesATargetInFreeAirAtBoundedSpeed) {
  const auto& m = crawler();
  World w(m, freeAir());
  const Eigen::VectorXd target = vec({0.15, 0.8});  // elbow from 0: 0.8 rad at up to 4 rad/s
  w.setServoTargets(target);
  double peak_speed = 0.0;
  for (int k = 0; k < 480; ++k) {  // 2 s at 240 Hz
    w.step();
    peak_speed = std::max(peak_speed, w.jointVelocities().cwiseAbs().maxCoeff());
  }
  EXPECT_LT((w.jointPositions() - target).cwiseAbs().maxCoeff(), 0.01)
      << w.jointPositions().transpose();
  EXPECT_GT(peak_speed, 3.0);                                  // it moved at speed
  EXPECT_LT(peak_speed, 4.0 * 1.05 + 0.05);                    // URDF velocity limit 4 rad/s
  EXPECT_LT(w.jointVelocities().cwiseAbs().maxCoeff(), 0.05);  // and stopped there
}

TEST(World, TargetsOutsideTheLimitsAreClampedToThem) {
  World w(crawler(), freeAir());
  w.setServoTargets(vec({5.0, -5.0}));
  for (int k = 0; k < 480; ++k) w.step();
  EXPECT_NEAR(w.jointPositions()[0], 0.2, 0.02);   // shoulder upper limit
  EXPECT_NEAR(w.jointPositions()[1], -0.9, 0.02);  // elbow lower limit
}

TEST(World, JointLimitHoldsAgainstAStrongFastCommand) {
  // A strong (50 N m), fast (30 rad/s) servo with a heavy arm swung into its limit; with a
  // high servo gain it arrives at full speed. The limit constraint must stop it.
  const std::string xml =
      "<robot name=\"strong\"><link name=\"base\"><inertial><mass value=\"5\"/>"
      "<inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
      "<collision><geometry><box size=\"0.3 0.3 0.1\"/></geometry></collision></link>"
      "<link name=\"arm\"><inertial><origin xyz=\"0.2 0 0\"/><mass value=\"1\"/>"
      "<inertia ixx=\"0.001\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" "
      "iyz=\"0\"/></inertial></link>"
      "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
      "<axis xyz=\"0 1 0\"/><limit lower=\"-0.5\" upper=\"0.5\" effort=\"50\" "
      "velocity=\"30\"/></joint></robot>";
  const robot::RobotModel m = robot::loadUrdfString(xml, "strong.urdf");
  WorldConfig c = freeAir();
  c.servo_gain = 1000.0;
  World w(m, c, vec({0.5}));
  w.setServoTargets(vec({-0.5}));
  double lowest = 1.0;
  for (int k = 0; k < 240; ++k) {
    w.step();
    lowest = std::min(lowest, w.jointPositions()[0]);
  }
  EXPECT_GT(lowest, -0.5 - 0.05);
  EXPECT_NEAR(w.jointPositions()[0], -0.5, 0.02);
}

TEST(World, TouchBitFlipsWhenTheTipLandsAndAgainWhenItLifts) {
  WorldConfig c;
  c.base_pose.translation() = Eigen::Vector3d(0, 0, 0.0502);  // body bottom 0.2 mm above the ground
  World w(crawler(), c);
  for (int k = 0; k < 60; ++k) w.step();
  ASSERT_FALSE(w.touching(0)) << "upper arm level at rest: the hanging tip 5 mm in the air";
  w.setServoTargets(vec({0.2, 0.0}));  // shoulder down: tip to the ground
  int landed = -1;
  for (int k = 0; k < 480 && landed < 0; ++k) {
    w.step();
    if (w.touching(0)) landed = k;
  }
  ASSERT_GE(landed, 0) << "tip never touched the ground";
  for (int k = 0; k < 120; ++k) w.step();
  EXPECT_TRUE(w.touching(0)) << "tip pressed down stays in contact";
  w.setServoTargets(vec({-0.2, 0.0}));  // shoulder up
  int lifted = -1;
  for (int k = 0; k < 480 && lifted < 0; ++k) {
    w.step();
    if (!w.touching(0)) lifted = k;
  }
  EXPECT_GE(lifted, 0) << "tip never left the ground";
  for (int k = 0; k < 120; ++k) w.step();
  EXPECT_FALSE(w.touching(0));
}

TEST(World, SameCommandsGiveBitIdenticalStates) {
  auto run = [] {
    WorldConfig c;
    c.base_pose.translation() = Eigen::Vector3d(0, 0, 0.032);
    World w(crawler(), c);
    std::vector<double> trace;
    for (int k = 0; k < 600; ++k) {
      if (k % 50 == 0) w.setServoTargets(vec({std::sin(k * 0.1), 1.1 + std::cos(k * 0.07)}));
      w.step();
      for (const auto& p : w.linkPoses())
        trace.insert(trace.end(), p.matrix().data(), p.matrix().data() + 16);
    }
    return trace;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(World, RestsOnTheGroundUnderGravity) {
  WorldConfig c;
  c.base_pose.translation() = Eigen::Vector3d(0, 0, 0.06);
  World w(crawler(), c);
  for (int k = 0; k < 480; ++k) w.step();
  EXPECT_NEAR(w.basePosition().z(), 0.05, 0.003);  // half the body's height
  EXPECT_LT(w.baseVelocity().norm(), 1e-3);
  EXPECT_TRUE(w.finite());
}

// A UV sphere of `radius` as an OBJ file with many vertices (more than the hull path's
// direct-use limit, so the convex hull is computed).
std::string writeSphereObj(double radius, int rings, int segments) {
  const std::string path = std::string(CRAWLER_BINARY_DIR) + "/world_test_sphere.obj";
  std::ofstream f(path);
  f << "v 0 0 " << radius << "\n";
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double th = M_PI * r / rings, ph = 2 * M_PI * s / segments;
      f << "v " << radius * std::sin(th) * std::cos(ph) << " "
        << radius * std::sin(th) * std::sin(ph) << " " << radius * std::cos(th) << "\n";
    }
  f << "v 0 0 " << -radius << "\n";
  auto idx = [&](int r, int s) { return 2 + (r - 1) * segments + (s % segments); };
  const int last = 2 + (rings - 1) * segments;
  for (int s = 0; s < segments; ++s) f << "f 1 " << idx(1, s) << " " << idx(1, s + 1) << "\n";
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s)
      f << "f " << idx(r, s) << " " << idx(r + 1, s) << " " << idx(r + 1, s + 1) << " "
        << idx(r, s + 1) << "\n";
  for (int s = 0; s < segments; ++s)
    f << "f " << idx(rings - 1, s + 1) << " " << idx(rings - 1, s) << " " << last << "\n";
  return path;
}

TEST(World, AMeshCollidesAsItsConvexHull) {
  const std::string obj = writeSphereObj(0.05, 12, 16);  // 178 vertices
  const std::string xml =
      "<robot name=\"ball\"><link name=\"base\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"0.001\" iyy=\"0.001\" izz=\"0.001\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
      "</inertial><collision><geometry><mesh filename=\"" +
      obj +
      "\"/></geometry></collision>"
      "</link><link name=\"arm\"><inertial><mass value=\"0.01\"/><inertia ixx=\"1e-6\" "
      "iyy=\"1e-6\" izz=\"1e-6\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
      "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
      "<axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
      "</joint></robot>";
  const robot::RobotModel m = robot::loadUrdfString(xml, "ball.urdf");
  ASSERT_GT(m.links()[0].collisions[0].geometry.mesh->vertices.size(), 100u);
  WorldConfig c;
  c.base_pose.translation() = Eigen::Vector3d(0, 0, 0.08);
  World w(m, c);
  for (int k = 0; k < 720; ++k) w.step();
  // the hull of the sphere's vertices plus Bullet's 1 mm hull margin
  EXPECT_NEAR(w.basePosition().z(), 0.05 + 0.001, 0.002);
  EXPECT_TRUE(w.finite());
  std::filesystem::remove(obj);
}

TEST(World, TheMeshCrawlerRestsOnItsBodyHull) {
  const robot::RobotModel m =
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler_mesh.urdf");
  WorldConfig c;
  c.base_pose.translation() = Eigen::Vector3d(0, 0, 0.04);
  World w(m, c);
  for (int k = 0; k < 480; ++k) w.step();
  EXPECT_NEAR(w.basePosition().z(), 0.03 + 0.001, 0.003);  // body.obj reaches 3 cm below
  EXPECT_LT(w.baseVelocity().norm(), 5e-3);
  // lowering the arm puts the icosphere tip on the ground
  Eigen::VectorXd down(2);
  down << 0.9, 0.4;
  w.setServoTargets(down);
  bool touched = false;
  for (int k = 0; k < 480 && !touched; ++k) {
    w.step();
    touched = w.touching(0);
  }
  EXPECT_TRUE(touched);
}

}  // namespace
}  // namespace crawler::sim
