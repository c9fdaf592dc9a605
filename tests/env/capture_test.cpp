// Tests of lib/crawler/env/capture.hpp: frames at a fixed simulated-time rate, and the gait
// cycle picked from a joint trajectory.
#include "crawler/env/capture.hpp"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "crawler/env/keyframe_gait.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::env {
namespace {

std::vector<CapturedFrame> sine(int n, double fps, double period) {
  std::vector<CapturedFrame> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    f[static_cast<std::size_t>(i)].t = i / fps;
    f[static_cast<std::size_t>(i)].q = Eigen::Vector2d(std::sin(2 * M_PI * i / fps / period),
                                                       std::cos(2 * M_PI * i / fps / period));
  }
  return f;
}

TEST(PickCycle, FindsTheKnownPeriodOfASine) {
  double period = 0.0;
  Motion motion = Motion::Aperiodic;
  const std::vector<std::size_t> idx = pickCycle(sine(150, 30.0, 0.8), 6, &period, &motion);
  EXPECT_EQ(motion, Motion::Cycle);
  EXPECT_NEAR(period, 0.8, 1.0 / 30.0 + 1e-9) << "within one frame";
  ASSERT_EQ(idx.size(), 6u);
  EXPECT_EQ(idx.back() < 150u, true);
  for (std::size_t i = 1; i < idx.size(); ++i) EXPECT_GT(idx[i], idx[i - 1]);
}

TEST(PickCycle, StillJointsAndNoPeriodAreSaid) {
  std::vector<CapturedFrame> still = sine(60, 30.0, 1.0);
  for (auto& f : still) f.q.setConstant(0.3);
  double period = 0.0;
  Motion motion = Motion::Cycle;
  EXPECT_EQ(pickCycle(still, 4, &period, &motion).size(), 4u);
  EXPECT_EQ(motion, Motion::Still);
  std::vector<CapturedFrame> drift = sine(90, 30.0, 1.0);
  for (std::size_t i = 0; i < drift.size(); ++i) drift[i].q.setConstant(0.01 * double(i * i));
  pickCycle(drift, 4, &period, &motion);
  EXPECT_EQ(motion, Motion::Aperiodic);
}

TEST(CaptureEpisode, FramesComeAtTheFixedSimulatedRate) {
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  CrawlerEnv env(model);
  KeyframeGait gait = KeyframeGait::load(std::string(CRAWLER_SOURCE_DIR) + "/assets/gaits/crawler.gait");
  const Capture c = captureEpisode(env, gait, 40, 30.0, 0);
  ASSERT_EQ(c.frames.size(), 40u);
  EXPECT_GT(c.steps, 0);
  EXPECT_FALSE(c.faulted);
  EXPECT_EQ(c.frames.front().t, 0.0);
  for (std::size_t i = 1; i < c.frames.size(); ++i)
    EXPECT_NEAR(c.frames[i].t - c.frames[i - 1].t, 1.0 / 30.0, 1.0 / 240.0 + 1e-9) << i;
  const Capture one = captureEpisode(env, gait, 1, 30.0, 0);
  EXPECT_EQ(one.frames.size(), 1u);
  EXPECT_EQ(one.steps, 0) << "one frame takes no step";
  EXPECT_THROW(captureEpisode(env, gait, 0, 30.0, 0), std::invalid_argument);
  EXPECT_FALSE(c.fell);
}

TEST(CaptureEpisode, AFallEndsTheCaptureWithTheFramesUpToIt) {
  // max_tilt 1 degree: the crawler's gait rocks its body past it within the first steps
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  CrawlerEnvConfig config;
  config.max_tilt = 1.0;
  CrawlerEnv env(model, config);
  KeyframeGait gait =
      KeyframeGait::load(std::string(CRAWLER_SOURCE_DIR) + "/assets/gaits/crawler.gait");
  const Capture c = captureEpisode(env, gait, 150, 30.0, 0);
  EXPECT_TRUE(c.fell);
  EXPECT_FALSE(c.faulted);
  EXPECT_GT(c.frames.size(), 1u);
  EXPECT_LT(c.frames.size(), 150u) << "the capture stops at the fall";
}

}  // namespace
}  // namespace crawler::env
