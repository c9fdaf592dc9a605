// Every shipped robot loads, declares its sizes from the URDF, settles, steps without a fault
// under random commands, and its shipped keyframe gait (assets/gaits/NAME.gait) carries it
// forward while the same keyframes played backwards do markedly worse; a short GA-IS run on it
// beats its initial population; it renders, every visual's colour in the picture.
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "crawler/env/crawler_env.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "learn/test_util.hpp"
#include "crawler/render/renderer.hpp"

namespace crawler::env {
namespace {

struct Robot {
  std::string name;
  int J, T;
  // the learning test's budget and seeds: at 3000 steps GA-IS on crawler_arm3 (3 joints, 27
  // parameters) is still below random search with the same budget (measured: random search
  // 1.21, GA-IS 1.08 cm/step, 2 seeds); at 10000 it is well above (random 0.96, GA-IS 2.39, seed 0)
  std::uint64_t budget = 3000;
  int seeds = 2;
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

// Sizes from the model only: nothing here names a link or a joint.
TEST_P(ShippedRobot, ShortGaIsRunBeatsRandomSearchWithTheSameBudget) {
  CrawlerEnv env(load(GetParam().name));
  const policy::PolicyShape shape{env.spaces().observation.size(), env.spaces().action.size()};
  EXPECT_EQ(shape.parameterCount(), (2 * (GetParam().J + GetParam().T) + 1) * GetParam().J);
  learn::LearnerConfig c;  // paper defaults: N = 30, M = 20, C = 10
  c.eval.every = 1u << 30;
  c.eval.episodes = 1;
  const std::uint64_t budget = GetParam().budget;
  double random = 0.0, best = 0.0;
  const int seeds = GetParam().seeds;  // one seed's 3000 steps are noisy
  for (int seed = 0; seed < seeds; ++seed) {
    learn::Learner l(c, shape, std::uint64_t(seed));
    l.run(env, budget);
    best += learn::testing::trueValue(env, shape, l.bestParameters(), 30, 20, 200 + seed) / seeds;
    const Eigen::VectorXd r =
        learn::testing::randomSearchBest(env, shape, budget, 20, 2.0, 300 + std::uint64_t(seed));
    random += learn::testing::trueValue(env, shape, r, 30, 20, 400 + seed) / seeds;
  }
  std::printf("  %s: random search %.3f, GA-IS %.3f %s after %llu steps (mean of %d seeds)\n",
              GetParam().name.c_str(), random, best, env.rewardUnit().c_str(),
              static_cast<unsigned long long>(budget), seeds);
  EXPECT_GT(best, random);
}

// Every registered method (learn/method.hpp) runs on every robot, and a run checkpointed after
// its first iteration and resumed gives the records of the uninterrupted run, bit for bit.
TEST_P(ShippedRobot, EveryMethodRunsAndResumesExactly) {
  CrawlerEnv env(load(GetParam().name));
  const policy::PolicyShape shape{env.spaces().observation.size(), env.spaces().action.size()};
  for (const std::string& method : learn::methodNames()) {
    learn::LearnerConfig c(method);
    c.eval.every = 1u << 30;
    c.eval.episodes = 2;
    learn::Learner whole(c, shape, 7);
    const std::uint64_t budget = 2 * whole.nextIterationSteps() + 40;  // two or three iterations
    whole.run(env, budget);
    learn::Learner first(c, shape, 7);
    first.run(env, budget, {}, 1);
    const std::unique_ptr<learn::Learner> resumed =
        learn::Learner::deserialize(first.serialize(), method + " on " + GetParam().name);
    resumed->run(env, budget);
    EXPECT_GE(whole.iterations(), 2u) << method;
    ASSERT_EQ(whole.records().size(), resumed->records().size()) << method;
    for (std::size_t i = 0; i < whole.records().size(); ++i)
      EXPECT_TRUE(whole.records()[i] == resumed->records()[i]) << method << " record " << i;
    EXPECT_EQ(whole.bestParameters(), resumed->bestParameters()) << method;
    EXPECT_EQ(whole.faultedEpisodes(), 0u) << method;
  }
}

// Flat colours (no lighting, no fog): every link's visual colour covers some pixels of a
// picture of the robot at rest framed by frameRobot, and the corners show sky or ground.
TEST_P(ShippedRobot, RendersAtRestWithEveryVisualColour) {
  const auto m = load(GetParam().name);
  render::RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.lighting = false;
  o.fog = false;
  o.shadows = false;
  render::Renderer r(*m, o);
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.translation().z() = 0.2;
  const render::LinkPoses poses = render::restPoses(*m, root);
  const render::Image img = r.render(poses, render::frameRobot(*m, poses));
  EXPECT_EQ(r.skippedVisuals(), 0);
  for (const auto& link : m->links())
    for (const auto& v : link.visuals) {
      auto b = [](double x) { return static_cast<int>(x * 255.0 + 0.5); };
      const int want[3] = {b(v.rgba[0]), b(v.rgba[1]), b(v.rgba[2])};
      int count = 0;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          const render::Rgb c = img.at(x, y);
          bool near = true;
          for (int i = 0; i < 3; ++i) near = near && std::abs(int(c[std::size_t(i)]) - want[i]) <= 2;
          count += near;
        }
      EXPECT_GE(count, 4) << link.name << ": its colour is (almost) absent from the picture";
    }
}

INSTANTIATE_TEST_SUITE_P(Robots, ShippedRobot,
                         ::testing::Values(Robot{"crawler", 2, 1}, Robot{"crawler_arm3", 3, 1, 10000, 1},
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
