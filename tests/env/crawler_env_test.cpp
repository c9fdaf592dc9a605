#include "crawler/env/crawler_env.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "crawler/env/episode.hpp"
#include "crawler/env/keyframe_gait.hpp"

namespace crawler::env {
namespace {

std::shared_ptr<const robot::RobotModel> crawler() {
  static const auto m = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  return m;
}

// The hand-made gait: the paper's cycle with extreme targets (reach, lower, pull back, lift).
KeyframeGait handGait() {
  return KeyframeGait::load(std::string(CRAWLER_SOURCE_DIR) + "/assets/gaits/crawler.gait");
}

// The search-tuned gait used as the experiments' reference line.
KeyframeGait fastGait() {
  return KeyframeGait::load(std::string(CRAWLER_SOURCE_DIR) + "/assets/gaits/crawler-fast.gait");
}

Eigen::VectorXd vec(double a, double b) {
  Eigen::VectorXd v(2);
  v << a, b;
  return v;
}

TEST(CrawlerEnv, DeclaresSpacesFromTheModel) {
  CrawlerEnv env(crawler());
  EXPECT_EQ(env.spaces().observation.size(), 3);
  EXPECT_EQ(env.spaces().action.size(), 2);
  const Eigen::VectorXd obs = env.reset(0);
  EXPECT_TRUE(env.spaces().observation.contains(obs));
  EXPECT_EQ(obs[2], 0.0) << "the rest pose holds the tip in the air";
  EXPECT_NEAR(env.bodyPosition().z(), 0.05, 0.002) << "settled on the ground";
}

TEST(CrawlerEnv, HandMadeGaitCrawlsForwardAndItsMirrorDoesNot) {
  CrawlerEnv env(crawler());
  const GaitRun forward = runGait(env, handGait(), 80);
  const double x_forward = env.bodyPosition().x();
  const GaitRun backward = runGait(env, handGait().mirrored(), 80);
  const double x_backward = env.bodyPosition().x();
  std::printf("  gait: %.1f cm in %.1f s (mean reward %.3f cm/step); mirrored: %.1f cm (%.3f cm/step)\n",
              100 * x_forward, forward.sim_seconds, forward.mean_reward, 100 * x_backward,
              backward.mean_reward);
  EXPECT_GT(x_forward, 0.10) << "80 steps of the hand gait crawl at least 10 cm";
  EXPECT_GT(forward.mean_reward, 0.1);
  EXPECT_LT(x_backward, 0.0);
  EXPECT_LT(backward.mean_reward, 0.0);
}

TEST(CrawlerEnv, RandomActionsGoNowhereFast) {
  CrawlerEnv env(crawler());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int episode = 0; episode < 20; ++episode) {
    env.reset(static_cast<std::uint64_t>(episode));
    for (int k = 0; k < 20; ++k) {
      const StepResult r = env.step(vec(u(rng), u(rng)));
      EXPECT_TRUE(env.spaces().observation.contains(r.observation));
      sum += r.reward;
      sum2 += r.reward * r.reward;
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const GaitRun gait = runGait(env, fastGait(), 80);
  std::printf("  random actions: mean %.3f cm/step (sd %.3f, %d steps); tuned gait %.3f cm/step\n",
              mean, sd, n, gait.mean_reward);
  EXPECT_LT(std::abs(mean), 0.25 * gait.mean_reward);
}

TEST(CrawlerEnv, TunedGaitCrawlsMetres) {
  CrawlerEnv env(crawler());
  const GaitRun run = runGait(env, fastGait(), 80);
  std::printf("  tuned gait: %.1f cm in %.1f s (%.3f cm/step)\n", 100 * env.bodyPosition().x(),
              run.sim_seconds, run.mean_reward);
  EXPECT_GT(env.bodyPosition().x(), 3.0) << "80 steps of the tuned gait crawl over 3 m";
  EXPECT_LT(std::abs(env.bodyPosition().y()), 0.05) << "and straight";
}

TEST(CrawlerEnv, StepsEndByReachingTouchingOrTimingOut) {
  CrawlerEnv env(crawler());
  env.reset(0);
  StepResult r = env.step(vec(0.2, 0.3));  // in the air: reachable
  EXPECT_EQ(r.end, StepEnd::Reached);
  EXPECT_GT(r.substeps, 1);
  EXPECT_NEAR(r.sim_seconds, r.substeps / env.config().physics_hz, 1e-9);
  r = env.step(vec(1.0, 0.2));  // shoulder down: the tip lands before the target
  EXPECT_EQ(r.end, StepEnd::TouchChanged);
  EXPECT_EQ(r.observation[2], 1.0);
  CrawlerEnvConfig quick;
  quick.step_timeout = 0.05;  // too short for a long swing in the air
  CrawlerEnv hasty(crawler(), quick);
  hasty.reset(0);
  r = hasty.step(vec(0.0, 1.0));
  EXPECT_EQ(r.end, StepEnd::Timeout);
  EXPECT_EQ(r.substeps, static_cast<int>(std::lround(quick.step_timeout * quick.physics_hz)));
  EXPECT_EQ(hasty.totalSubsteps(), static_cast<std::uint64_t>(r.substeps));
  EXPECT_EQ(env.totalSteps(), 2u);
}

TEST(CrawlerEnv, SameActionsGiveBitIdenticalEpisodes) {
  auto run = [] {
    CrawlerEnv env(crawler());
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> trace;
    for (int episode = 0; episode < 3; ++episode) {
      const Eigen::VectorXd o = env.reset(static_cast<std::uint64_t>(episode));
      trace.insert(trace.end(), o.data(), o.data() + o.size());
      for (int k = 0; k < 20; ++k) {
        const StepResult r = env.step(vec(u(rng), u(rng)));
        trace.insert(trace.end(), r.observation.data(), r.observation.data() + r.observation.size());
        trace.push_back(r.reward);
        trace.push_back(r.sim_seconds);
      }
      const Eigen::Vector3d x = env.bodyPosition();
      trace.insert(trace.end(), x.data(), x.data() + 3);
    }
    return trace;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(CrawlerEnv, ResetStartsFromTheSameRestPose) {
  CrawlerEnv env(crawler());
  const Eigen::VectorXd o1 = env.reset(0);
  const Eigen::Vector3d x1 = env.bodyPosition();
  for (int k = 0; k < 10; ++k) env.step(vec(0.9, 0.9));
  const Eigen::VectorXd o2 = env.reset(1);
  EXPECT_EQ(std::memcmp(o1.data(), o2.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(x1, env.bodyPosition());
}

TEST(CrawlerEnv, AFaultEndsTheEpisodeCleanly) {
  CrawlerEnvConfig c;
  c.fault_speed = 1e-6;  // any motion counts as a blow-up
  CrawlerEnv env(crawler(), c);
  env.reset(0);
  StepResult r = env.step(vec(0.9, 0.9));
  EXPECT_EQ(r.end, StepEnd::Fault);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_TRUE(r.observation.allFinite());
  r = env.step(vec(0.1, 0.1));
  EXPECT_EQ(r.end, StepEnd::Fault);
  EXPECT_EQ(r.substeps, 0);
  env.reset(0);
}

// The angle [degrees] between world up and the root's settled up (`up_in_root`) now.
double tiltDegrees(const CrawlerEnv& env, const Eigen::Vector3d& up_in_root) {
  const Eigen::Isometry3d root = env.linkPoses()[static_cast<std::size_t>(env.model().rootLink())];
  const double z = std::clamp((root.linear() * up_in_root).z(), -1.0, 1.0);
  return std::acos(z) * 180.0 / 3.14159265358979323846;
}

TEST(CrawlerEnv, MaxTiltEndsTheStepAtTheFirstSubstepPastItAndChangesNothingBefore) {
  // The fast gait rocks the crawler's body. Run once with the check off, recording the body's
  // tilt after every substep; then with max_tilt at half the largest tilt seen: every step is
  // bit-identical until the first substep past the limit, and there the step ends Fell, with
  // reward 0 and the episode worth 0 (runEpisode's fall rule), not faulted.
  Eigen::Vector3d up_in_root;
  {
    CrawlerEnv probe(crawler());
    probe.reset(0);
    up_in_root = probe.linkPoses()[static_cast<std::size_t>(probe.model().rootLink())]
                     .linear().transpose() * Eigen::Vector3d::UnitZ();
  }
  std::vector<double> tilts;  // after each substep, check off
  KeyframeGait free_gait = fastGait();
  CrawlerEnv free_env(crawler());
  free_env.setSubstepObserver([&](double) { tilts.push_back(tiltDegrees(free_env, up_in_root)); });
  const EpisodeRun free_run = runEpisode(free_env, free_gait, 40, 0);
  ASSERT_EQ(free_run.episode.length(), 40);
  const double most = *std::max_element(tilts.begin(), tilts.end());
  ASSERT_GT(most, 2.0) << "the gait rocks the body";
  EXPECT_LT(tilts.front(), 0.5) << "it starts from the settled pose";

  CrawlerEnvConfig c;
  c.max_tilt = most / 2;
  const auto first_past =
      std::find_if(tilts.begin(), tilts.end(), [&](double t) { return t > c.max_tilt; });
  const long substeps_until_fall = (first_past - tilts.begin()) + 1;
  CrawlerEnv env(crawler(), c);
  KeyframeGait gait = fastGait();
  Eigen::VectorXd x = env.reset(0);
  gait.restart();
  long substeps = 0;
  int t = 0;
  for (;; ++t) {
    ASSERT_LT(t, 40) << "the limit was passed in the free run, so it must end a step";
    const Eigen::VectorXd a = gait.act(x, t);
    const StepResult r = env.step(a);
    gait.observe(x, t, a, r);
    substeps += r.substeps;
    if (r.end == StepEnd::Fell) {
      EXPECT_EQ(r.reward, 0.0);
      break;
    }
    ASSERT_EQ(r.reward, free_run.episode.rewards(t)) << "step " << t << " is the free run's";
    x = r.observation;
  }
  EXPECT_EQ(substeps, substeps_until_fall) << "the fall is the first substep past max_tilt";
  EXPECT_GT(tiltDegrees(env, up_in_root), c.max_tilt);

  KeyframeGait again = fastGait();
  const EpisodeRun run = runEpisode(env, again, 40, 0);
  EXPECT_EQ(run.episode.length(), t + 1);
  EXPECT_EQ(run.last_end, StepEnd::Fell);
  EXPECT_FALSE(run.episode.faulted);
  EXPECT_TRUE(run.episode.fell);
  EXPECT_EQ(run.episode.rewards.cwiseAbs().sum(), 0.0);
}

TEST(CrawlerEnv, MaxTiltIsJudgedFromTheSettledPoseSoHoldingStillNeverFalls) {
  CrawlerEnvConfig c;
  c.max_tilt = 0.5;  // degrees
  CrawlerEnv env(crawler(), c);
  const Eigen::VectorXd rest = env.reset(0).head(2);
  for (int k = 0; k < 20; ++k) ASSERT_NE(env.step(rest).end, StepEnd::Fell) << "step " << k;
}

TEST(CrawlerEnv, RejectsBadActionsAndConfigs) {
  CrawlerEnv env(crawler());
  env.reset(0);
  EXPECT_THROW(env.step(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(env.step(vec(std::nan(""), 0.5)), std::invalid_argument);
  CrawlerEnvConfig c;
  c.step_timeout = -1;
  try {
    CrawlerEnv bad(crawler(), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_timeout"), std::string::npos);
  }
  for (const double tilt : {0.0, -1.0, 180.5}) {
    CrawlerEnvConfig t;
    t.max_tilt = tilt;
    EXPECT_THROW(t.validate(), std::invalid_argument) << tilt;
  }
}

TEST(CrawlerEnv, RewardIsForwardTravelInCentimetresAndSumsToTheEpisodesProgress) {
  CrawlerEnv env(crawler());
  EXPECT_EQ(env.rewardUnit(), "cm/step");
  env.reset(0);
  const double start = env.bodyPosition().x();
  double sum = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double x0 = env.bodyPosition().x();
    const StepResult r = env.step(handGait().keyframes()[static_cast<std::size_t>(k % 4)]);
    EXPECT_NEAR(r.reward, 100.0 * (env.bodyPosition().x() - x0), 1e-9);
    sum += r.reward;
  }
  EXPECT_NEAR(sum, 100.0 * (env.bodyPosition().x() - start), 1e-9);
}

TEST(CrawlerEnv, SpeedRewardIsTheFlooredSpeedInCentimetresPerSecond) {
  CrawlerEnvConfig c;
  c.reward = RewardKind::Speed;
  CrawlerEnv env(crawler(), c);
  EXPECT_EQ(env.rewardUnit(), "cm/s");
  env.reset(0);
  for (int k = 0; k < 40; ++k) {
    const double x0 = env.bodyPosition().x();
    const StepResult r = env.step(handGait().keyframes()[static_cast<std::size_t>(k % 4)]);
    const double dx = env.bodyPosition().x() - x0;
    EXPECT_NEAR(r.reward, 100.0 * dx / std::max(r.sim_seconds, c.min_reward_duration), 1e-9);
  }
}


TEST(CrawlerEnv, HeadingTurnsTheForwardDirectionOfTheReward) {
  // forwardTravel is the displacement projected on the heading, exactly x at heading 0
  const Eigen::Vector3d moved(0.3, -0.2, 0.7);
  EXPECT_EQ(forwardTravel(moved, 0.0), 0.3);
  EXPECT_NEAR(forwardTravel(moved, 90.0), -0.2, 1e-15);
  EXPECT_NEAR(forwardTravel(moved, 180.0), -0.3, 1e-15);
  EXPECT_NEAR(forwardTravel(moved, -90.0), 0.2, 1e-15);
  EXPECT_NEAR(forwardTravel(moved, 45.0), (0.3 - 0.2) / std::sqrt(2.0), 1e-15);
  // the same gait earns the x travel at heading 0, its negative at 180, the y travel at 90
  for (double heading : {0.0, 90.0, 180.0}) {
    CrawlerEnvConfig c;
    c.heading = heading;
    CrawlerEnv env(crawler(), c);
    env.reset(0);
    double sum = 0.0;
    const Eigen::Vector3d start = env.bodyPosition();
    for (int k = 0; k < 20; ++k)
      sum += env.step(handGait().keyframes()[static_cast<std::size_t>(k % 4)]).reward;
    const Eigen::Vector3d travel = env.bodyPosition() - start;
    const double expected = heading == 0.0 ? travel.x() : heading == 90.0 ? travel.y() : -travel.x();
    EXPECT_NEAR(sum, 100.0 * expected, 1e-9) << "heading " << heading;
    if (heading == 180.0) {
      EXPECT_LT(sum, -10.0) << "the hand gait crawls backward seen from +x turned round";
    }
  }
  CrawlerEnvConfig bad;
  bad.heading = 400.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(CrawlerEnv, ActionRangeNarrowsEachPositionServoAroundItsRestTarget) {
  // the crawler's joints: rest target 0 inside each range; action 0 and 1 reach
  // rest - f (rest - lower) and rest + f (upper - rest)
  const auto model = crawler();
  for (double f : {1.0, 0.25}) {
    CrawlerEnvConfig c;
    c.action_range = f;
    c.step_timeout = 5.0;
    CrawlerEnv env(model, c);
    for (double a : {0.0, 1.0}) {
      env.reset(0);
      // a touch change ends a step early: hold the action until it is reached
      StepResult r = env.step(vec(a, a));
      for (int k = 0; k < 10 && r.end != StepEnd::Reached; ++k) r = env.step(vec(a, a));
      ASSERT_EQ(r.end, StepEnd::Reached) << "f " << f << " action " << a;
      const Eigen::VectorXd q = env.jointPositions();
      for (int i = 0; i < 2; ++i) {
        const auto& j = model->joints()[static_cast<std::size_t>(model->actuatedJoints()[static_cast<std::size_t>(i)])];
        const double rest = std::clamp(0.0, j.lower, j.upper);
        const double target = a == 0.0 ? rest - f * (rest - j.lower) : rest + f * (j.upper - rest);
        EXPECT_NEAR(q[i], target, c.target_tolerance * f * (j.upper - j.lower) + 1e-9)
            << "f " << f << " action " << a << " joint " << i;
      }
    }
  }
  CrawlerEnvConfig bad;
  bad.action_range = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(CrawlerEnv, StepEndReachedIgnoresTouchChangesButStillObservesThem) {
  for (bool touch_ends : {true, false}) {
    CrawlerEnvConfig c;
    c.touch_ends_step = touch_ends;
    CrawlerEnv env(crawler(), c);
    env.reset(0);
    int touch_ends_seen = 0, touch_flips = 0;
    double last_touch = 0.0;
    for (int k = 0; k < 40; ++k) {
      const StepResult r = env.step(handGait().keyframes()[static_cast<std::size_t>(k % 4)]);
      touch_ends_seen += r.end == StepEnd::TouchChanged;
      touch_flips += r.observation[2] != last_touch;
      last_touch = r.observation[2];
    }
    if (touch_ends) {
      EXPECT_GT(touch_ends_seen, 5) << "the hand gait's tip lands and lifts: steps end on touch";
    } else {
      EXPECT_EQ(touch_ends_seen, 0);
      EXPECT_GT(touch_flips, 5) << "the touch bit is still observed";
    }
  }
}

TEST(CrawlerEnv, ARobotOfPointMassesStepsLikeAnyOther) {
  // tests/robot/good/point_masses.urdf: a placeholder root, a zero-inertia leg on the hip and a
  // zero-inertia foot with the touch sensor (robot_model.hpp's point-mass rules). It stands on
  // the foot at reset (its touch bit is 1 from decision 0). Swung between the back end and the
  // middle of its range it never faults, the foot's touch bit flips as it lifts and lands, and
  // with steps that end only when reached, the hip reaches each target
  const auto m = std::make_shared<const robot::RobotModel>(robot::loadUrdfFile(
      std::string(CRAWLER_SOURCE_DIR) + "/tests/robot/good/point_masses.urdf"));
  for (const bool touch_ends_step : {true, false}) {
    CrawlerEnvConfig c;
    c.touch_ends_step = touch_ends_step;
    CrawlerEnv env(m, c);
    ASSERT_EQ(env.spaces().action.size(), 1);
    ASSERT_EQ(env.spaces().observation.size(), 2);  // the hip's angle and the foot's touch bit
    EXPECT_EQ(env.reset(0)(1), 1.0) << "the foot stands on the ground at reset";
    int touched = 0, reached = 0;
    for (int k = 0; k < 20; ++k) {
      const double target = k % 2 ? 0.5 : 0.0;
      const StepResult r = env.step(Eigen::VectorXd::Constant(1, target));
      ASSERT_NE(r.end, StepEnd::Fault) << "step " << k << ": " << env.lastFault();
      ASSERT_TRUE(r.observation.allFinite());
      touched += r.observation(1) == 1.0;
      if (r.end == StepEnd::Reached) {
        ++reached;
        EXPECT_NEAR(r.observation(0), target, 0.05) << "step " << k;
      }
    }
    if (touch_ends_step) {
      EXPECT_GT(touched, 0);
      EXPECT_LT(touched, 20);
    } else {
      EXPECT_EQ(reached, 20);
    }
  }
}

}  // namespace
}  // namespace crawler::env
