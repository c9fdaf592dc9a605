// Every shipped robot loads, declares its sizes from the URDF, settles, steps without a fault
// under random commands, and its shipped keyframe gait (assets/gaits/NAME.gait) carries it
// forward while the same keyframes played backwards do markedly worse; where a CI-sized GA-IS run
// measurably learns, it beats random search with the same budget by a margin; it renders, every
// visual's colour in the picture.
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/core/stats.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "learn/test_util.hpp"
#include "crawler/render/renderer.hpp"

namespace crawler::env {
namespace {

// The learning test of a robot: GA-IS with `budget` env steps, the true value of its best
// averaged over `seeds` seeds, must exceed `random_search` (the mean true value of random search
// with the same budget, measured by DISABLED_RandomSearchBaseline) by `margin`. seeds 0: no
// learning test, `why` says why.
struct Learning {
  std::uint64_t budget = 3000;
  int seeds = 0;
  double random_search = 0.0, margin = 0.0;
  const char* why = "";
};

struct Robot {
  std::string name;
  int J, T;
  Learning learning;
  bool stands_on_its_sensors = false;  // the legged robots' feet: touching at rest
};

// Measured per robot: GA-IS's best (true value over 30 episodes) for seeds 0-9 and random
// search with the same budget for its runs 0-9 (DISABLED_RandomSearchBaseline), in cm/step.
const Learning kCrawlerLearning{
    3000, 0, 0.0, 0.0,
    "the Bullet crawler's learning test is learn/crawler_integration_test (6,000 steps, 4 seeds)"};
// GA-IS at 10,000 steps: 1.73, sd 0.49 per seed over seeds 0-9 (the lowest 0.64), seeds 0-1 2.07;
// random search 0.72, sd 0.35 per run over runs 0-7. The margin, 0.30, is what a mean of 2 seeds
// fell below in 1 % of bootstrap draws from those 10. (At 3,000 steps random search wins: 1.21
// against 1.08, 2 seeds.)
const Learning kArm3Learning{10000, 2, 0.72, 0.30, ""};
const Learning kCylinderLearning{
    3000, 0, 0.0, 0.0,
    "no margin in CI time: GA-IS 0.81 against random search 0.70 cm/step at 3,000 steps "
    "(difference 0.11, sd 0.31 per seed, 10 seeds, 6 of them below random search); at 10,000 "
    "1.06 (sd 0.31, 10 seeds) against 0.61 (8 runs), but its initial population's best is "
    "already 0.67: a margin 4 seeds clear a GA that stopped learning also clears 1 time in 3"};
const Learning kTwinLearning{
    3000, 0, 0.0, 0.0,
    "no margin in CI time: GA-IS 0.78 against random search 0.72 cm/step at 3,000 steps "
    "(difference 0.06, sd 0.19 per seed, 10 seeds, 3 below); 1.10 against 0.91 at 10,000 (4 "
    "seeds); a random policy earns 0.61"};
const Learning kMeshLearning{
    3000, 0, 0.0, 0.0,
    "no margin in CI time: GA-IS 0.78 against random search 0.69 cm/step at 3,000 steps "
    "(difference 0.09, sd 0.30 per seed, 10 seeds, 4 below); 0.84 against 0.61 at 10,000 (4 "
    "seeds, one at 0.18)"};

// The legged robots (issue 24): no CI-sized learning test yet. With 8-12 joints a 20-step episode
// draws 160-240 actions and the children's ESS is about 1 (README, Robots from elsewhere), so a
// 3,000-step GA-IS run is not expected to beat random search; measured as issue 24 asks, they get
// a margin here.
const Learning kLeggedLearning{
    3000, 0, 0.0, 0.0,
    "not measured in CI time: a legged robot of 8-12 joints is issue 24's regime (children's ESS "
    "about 1)"};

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
  // the arm crawlers' rest pose holds every tip in the air; the legged robots stand on their feet,
  // and observe them touching from decision 0 (a fresh world's contacts are queried at reset)
  for (int s = 0; s < GetParam().T; ++s)
    EXPECT_EQ(obs[GetParam().J + s], GetParam().stands_on_its_sensors ? 1.0 : 0.0) << "sensor " << s;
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
  const Learning& t = GetParam().learning;
  if (t.seeds == 0) GTEST_SKIP() << t.why;
  learn::LearnerConfig c;  // paper defaults: N = 30, M = 20, C = 10
  c.eval.every = 1u << 30;
  c.eval.episodes = 1;
  double best = 0.0;
  for (int seed = 0; seed < t.seeds; ++seed) {
    learn::Learner l(c, shape, std::uint64_t(seed));
    l.run(env, t.budget);
    const double v = learn::testing::trueValue(env, shape, l.bestParameters(), 30, 20, 200 + seed);
    std::printf("  seed %d: GA-IS %.3f %s\n", seed, v, env.rewardUnit().c_str());
    best += v / t.seeds;
  }
  std::printf("  %s: GA-IS %.3f %s after %llu steps (mean of %d seeds), random search %.2f\n",
              GetParam().name.c_str(), best, env.rewardUnit().c_str(),
              static_cast<unsigned long long>(t.budget), t.seeds, t.random_search);
  EXPECT_GE(best, t.random_search + t.margin)
      << "random search " << t.random_search << ", margin " << t.margin << ", GA-IS " << best;
}

// Re-measures a robot's random search baseline (run with --gtest_also_run_disabled_tests): 8
// runs of random search with the learning test's budget, each run's best valued over 30
// episodes, as the learning test values GA-IS's.
TEST_P(ShippedRobot, DISABLED_RandomSearchBaseline) {
  CrawlerEnv env(load(GetParam().name));
  const policy::PolicyShape shape{env.spaces().observation.size(), env.spaces().action.size()};
  const std::uint64_t budget = GetParam().learning.budget;
  std::vector<double> values;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const Eigen::VectorXd r = learn::testing::randomSearchBest(env, shape, budget, 20, 2.0, 300 + seed);
    values.push_back(learn::testing::trueValue(env, shape, r, 30, 20, 400 + seed));
    std::printf("  run %llu: random search %.3f\n", static_cast<unsigned long long>(seed),
                values.back());
  }
  const double m = core::mean(values);
  std::printf("  %s, %llu steps: random search %.3f %s, sd %.3f per run (%zu runs)\n",
              GetParam().name.c_str(), static_cast<unsigned long long>(budget), m,
              env.rewardUnit().c_str(), core::sampleStddev(values, m), values.size());
}

// Every registered method (learn/method.hpp) runs on every robot, and a run checkpointed after
// its first iteration and resumed gives the records of the uninterrupted run, bit for bit.
TEST_P(ShippedRobot, EveryMethodRunsAndResumesExactly) {
  CrawlerEnv env(load(GetParam().name));
  const policy::PolicyShape shape{env.spaces().observation.size(), env.spaces().action.size()};
  for (const std::string& method : learn::methodNames()) {
    learn::LearnerConfig c(method);
    if (method == "cem") {  // rounds of 10 x 1 x 20 env steps (search's: 40 x 5 x 20)
      c.set("population", 10);
      c.set("episodes", 1);
    }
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
                         ::testing::Values(Robot{"crawler", 2, 1, kCrawlerLearning},
                                           Robot{"crawler_arm3", 3, 1, kArm3Learning},
                                           Robot{"crawler_cylinder", 2, 1, kCylinderLearning},
                                           Robot{"crawler_twin", 4, 2, kTwinLearning},
                                           Robot{"crawler_mesh", 2, 1, kMeshLearning},
                                           Robot{"quadruped8", 8, 4, kLeggedLearning, true},
                                           Robot{"quadruped12", 12, 4, kLeggedLearning, true},
                                           Robot{"hexapod", 12, 6, kLeggedLearning, true}),
                         [](const ::testing::TestParamInfo<Robot>& p) { return p.param.name; });

TEST(ShippedRobots, EveryUrdfInRobotsIsCovered) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/robots"))
    if (e.path().extension() == ".urdf") ++n;
  EXPECT_EQ(n, 8) << "a new robot in robots/ belongs in this test's list";
}

}  // namespace
}  // namespace crawler::env
