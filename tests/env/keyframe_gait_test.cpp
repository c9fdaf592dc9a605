#include "crawler/env/keyframe_gait.hpp"

#include <fstream>

#include <gtest/gtest.h>

namespace crawler::env {
namespace {

Eigen::VectorXd v1(double x) { return Eigen::VectorXd::Constant(1, x); }

TEST(KeyframeGait, AdvancesWhenTheJointsReachTheKeyframe) {
  KeyframeGait g({v1(0.2), v1(0.8)}, 0.05);
  StepResult r;
  r.observation = v1(0.5);
  r.end = StepEnd::TouchChanged;
  g.advance(r);
  EXPECT_EQ(g.action()[0], 0.2) << "not there yet: hold";
  r.observation = v1(0.23);
  g.advance(r);
  EXPECT_EQ(g.action()[0], 0.8);
  r.observation = v1(0.1);
  r.end = StepEnd::Timeout;
  g.advance(r);
  EXPECT_EQ(g.action()[0], 0.2) << "a timed-out keyframe is given up";
  EXPECT_EQ(g.mirrored().keyframes()[0][0], 0.8);
}

TEST(KeyframeGait, AdvancesWhenItsStepReachedANoisyTarget) {
  // with noise on the target (crawler gait --noise), the joints stop where the noisy target
  // was, away from the keyframe: a step that ended Reached still completes the keyframe
  KeyframeGait g({v1(0.2), v1(0.8)}, 0.05);
  StepResult r;
  r.observation = v1(0.35);
  r.end = StepEnd::TouchChanged;
  g.advance(r);
  EXPECT_EQ(g.action()[0], 0.2) << "interrupted by a touch change: repeat";
  r.end = StepEnd::Reached;
  g.advance(r);
  EXPECT_EQ(g.action()[0], 0.8);
}

TEST(KeyframeGait, LoadsFilesAndNamesBadOnes) {
  const std::string path = std::string(CRAWLER_BINARY_DIR) + "/gait_test.gait";
  {
    std::ofstream(path) << "# comment\nrobot two_joints  # the header\n0.1 0.2\n\n0.3 0.4 # trailing\n";
  }
  const KeyframeGait g = KeyframeGait::load(path);
  ASSERT_EQ(g.keyframes().size(), 2u);
  EXPECT_EQ(g.keyframes()[1][1], 0.4);
  EXPECT_EQ(g.robot(), "two_joints");
  EXPECT_EQ(g.mirrored().robot(), "two_joints");
  EXPECT_NO_THROW(g.checkRobot("two_joints", 2, path, "r.urdf"));
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no exception)");
  };
  EXPECT_EQ(message([&] { g.checkRobot("other", 2, path, "r.urdf"); }),
            path + ": a gait for robot 'two_joints', but r.urdf is robot 'other'");
  EXPECT_EQ(message([&] { g.checkRobot("two_joints", 3, path, "r.urdf"); }),
            path + ": keyframes have 2 values, r.urdf has 3 actuated joints");
  for (const char* bad : {"robot r\n0.1 x\n", "robot r\n0.1 1.5\n", "0.1 0.2\n",
                          "0.1 0.2\nrobot r\n", "robot\n0.1 0.2\n", "robot a b\n0.1 0.2\n"}) {
    {
      std::ofstream(path) << bad;
    }
    const std::string m = message([&] { (void)KeyframeGait::load(path); });
    EXPECT_EQ(m.rfind(path + ": ", 0), 0u) << bad << " -> " << m;
  }
  {
    std::ofstream(path) << "0.1 0.2\n";
  }
  EXPECT_NE(message([&] { (void)KeyframeGait::load(path); }).find("names no robot"),
            std::string::npos);
  EXPECT_THROW(KeyframeGait::load(path + ".missing"), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::env
