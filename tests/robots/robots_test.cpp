// Every shipped robot loads, declares its sizes from the URDF, settles, steps without a fault
// under random commands, and its shipped keyframe gait (assets/gaits/NAME.gait) carries it
// forward while the same keyframes played backwards do markedly worse.
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "env/crawler_env.hpp"
#include "env/keyframe_gait.hpp"

namespace crawler::env {
namespace {

struct Robot {
  std::string name;
  int J, T;
};

void PrintTo(const Robot& r, std::ostream* os) {
  *os << r.name;
}

const std::string kSource = CRAWLER_SOURCE_DIR;

std::shared_ptr<const robot::RobotModel> load(const std::string& name) {
  return std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(kSource + "/robots/" + name + ".urdf"));
}

class ShippedRobot : public ::testing::TestWithParam<Robot> {};

TEST_P(ShippedRobot, SizesComeFromTheUrdf) {
  const auto m = load(GetParam().name);
  EXPECT_EQ(m->actionSize(), GetParam().J);
  EXPECT_EQ(static_cast<int>(m->touchSensors().size()), GetParam().T);
  CrawlerEnv env(m);
  EXPECT_EQ(env.spaces().action.size(), GetParam().J);
  EXPECT_EQ(env.spaces().observation.size(), GetParam().J + GetParam().T);
  const Eigen::VectorXd obs = env.reset(0);
  EXPECT_TRUE(env.spaces().observation.contains(obs));
  for (int s = 0; s < GetParam().T; ++s)
    EXPECT_EQ(obs[GetParam().J + s], 0.0) << "the rest pose holds every tip in the air";
}

TEST_P(ShippedRobot, RandomCommandsNeverFault) {
  CrawlerEnv env(load(GetParam().name));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int e = 0; e < 3; ++e) {
    env.reset(static_cast<std::uint64_t>(e));
    for (int k = 0; k < 40; ++k) {
      Eigen::VectorXd a(GetParam().J);
      for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = u(rng);
      const StepResult r = env.step(a);
      ASSERT_NE(r.end, StepEnd::Fault) << "episode " << e << " step " << k;
      ASSERT_TRUE(std::isfinite(r.reward));
    }
  }
}

TEST_P(ShippedRobot, ShippedGaitCrawlsForward) {
  const std::string gait_file = kSource + "/assets/gaits/" + GetParam().name + ".gait";
  ASSERT_TRUE(std::filesystem::exists(gait_file)) << gait_file;
  const KeyframeGait gait = KeyframeGait::load(gait_file);
  CrawlerEnv env(load(GetParam().name));
  auto travel = [&](const KeyframeGait& g) {
    env.reset(0);
    const Eigen::Vector3d start = env.bodyPosition();
    runGait(env, g, 40);
    return Eigen::Vector3d(env.bodyPosition() - start);
  };
  const Eigen::Vector3d forward = travel(gait), backward = travel(gait.mirrored());
  std::printf("  %s: gait %+.1f cm (sideways %+.1f), mirrored %+.1f cm in 40 steps\n",
              GetParam().name.c_str(), 100 * forward.x(), 100 * forward.y(), 100 * backward.x());
  EXPECT_GT(forward.x(), 0.10) << "40 steps of the gait crawl at least 10 cm";
  EXPECT_LT(std::abs(forward.y()), 0.5 * forward.x()) << "mostly straight ahead";
  EXPECT_LT(backward.x(), 0.5 * forward.x());
}

INSTANTIATE_TEST_SUITE_P(Robots, ShippedRobot,
                         ::testing::Values(Robot{"crawler", 2, 1}, Robot{"crawler_arm3", 3, 1},
                                           Robot{"crawler_cylinder", 2, 1},
                                           Robot{"crawler_twin", 4, 2},
                                           Robot{"crawler_mesh", 2, 1}),
                         [](const ::testing::TestParamInfo<Robot>& p) { return p.param.name; });

TEST(ShippedRobots, EveryUrdfInRobotsIsCovered) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/robots"))
    if (e.path().extension() == ".urdf") ++n;
  EXPECT_EQ(n, 5) << "a new robot in robots/ belongs in this test's list";
}

}  // namespace
}  // namespace crawler::env
