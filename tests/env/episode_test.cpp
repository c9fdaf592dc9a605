// Tests of lib/crawler/env/episode.hpp: the one episode loop and its fault rule, on a scripted
// Env whose steps are known in advance.
#include "crawler/env/episode.hpp"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/env/keyframe_gait.hpp"

namespace crawler::env {
namespace {

// Observation = (step count / 100); reward of a step = 1 + its action; step `fault_at` (0-based)
// ends in `end_at` (a Fault unless told); every step lasts 0.25 s.
class ScriptedEnv final : public Env {
 public:
  explicit ScriptedEnv(int fault_at = -1, StepEnd end_at = StepEnd::Fault)
      : fault_at_(fault_at), end_at_(end_at) {
    spaces_.observation = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
    spaces_.action = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
  }
  const Spaces& spaces() const override { return spaces_; }
  Eigen::VectorXd reset(std::uint64_t seed) override {
    last_seed = seed;
    k_ = 0;
    ++resets;
    return Eigen::VectorXd::Zero(1);
  }
  StepResult step(const Eigen::VectorXd& a) override {
    StepResult r;
    r.reward = 1.0 + a[0];
    r.sim_seconds = 0.25;
    r.end = k_ == fault_at_ ? end_at_ : StepEnd::Reached;
    ++k_;
    ++total_;
    r.observation = Eigen::VectorXd::Constant(1, k_ / 100.0);
    return r;
  }
  std::uint64_t totalSteps() const override { return total_; }
  std::uint64_t totalSubsteps() const override { return total_; }
  std::string describe() const override { return "scripted"; }
  std::uint64_t last_seed = 0;
  int resets = 0;

 private:
  Spaces spaces_;
  int fault_at_;
  StepEnd end_at_;
  int k_ = 0;
  std::uint64_t total_ = 0;
};

// Acts 0.1 * t and records what it was told.
class Counting final : public Controller {
 public:
  void restart() override { ++restarts; }
  Eigen::VectorXd act(const Eigen::VectorXd& x, int t) override {
    seen_x.push_back(x[0]);
    return Eigen::VectorXd::Constant(1, 0.1 * t);
  }
  void observe(const Eigen::VectorXd&, int t, const Eigen::VectorXd&, const StepResult& r) override {
    observed_t.push_back(t);
    observed_reward.push_back(r.reward);
  }
  int restarts = 0;
  std::vector<double> seen_x, observed_reward;
  std::vector<int> observed_t;
};

TEST(RunEpisode, RecordsEveryDecisionInOrder) {
  ScriptedEnv env;
  Counting c;
  const EpisodeRun run = runEpisode(env, c, 5, 42);
  EXPECT_EQ(env.last_seed, 42u);
  EXPECT_EQ(c.restarts, 1);
  ASSERT_EQ(run.episode.length(), 5);
  EXPECT_FALSE(run.episode.faulted);
  EXPECT_DOUBLE_EQ(run.sim_seconds, 1.25);
  for (int t = 0; t < 5; ++t) {
    EXPECT_DOUBLE_EQ(run.episode.observations(0, t), t / 100.0) << "the observation before decision t";
    EXPECT_DOUBLE_EQ(c.seen_x[static_cast<std::size_t>(t)], t / 100.0);
    EXPECT_DOUBLE_EQ(run.episode.actions(0, t), 0.1 * t);
    EXPECT_DOUBLE_EQ(run.episode.rewards(t), 1.0 + 0.1 * t);
    EXPECT_EQ(c.observed_t[static_cast<std::size_t>(t)], t);
  }
}

TEST(RunEpisode, AFaultEndsTheEpisodeKeepsItsStepAndZeroesEveryReward) {
  ScriptedEnv env(/*fault_at=*/2);
  Counting c;
  const EpisodeRun run = runEpisode(env, c, 10, 0);
  ASSERT_EQ(run.episode.length(), 3) << "the faulting step is kept";
  EXPECT_TRUE(run.episode.faulted);
  EXPECT_EQ(run.last_end, StepEnd::Fault);
  EXPECT_EQ(run.episode.rewards.cwiseAbs().sum(), 0.0) << "a faulted episode is worth 0";
  EXPECT_EQ(run.episode.meanReward(), 0.0);
  ASSERT_EQ(c.observed_reward.size(), 3u);
  EXPECT_DOUBLE_EQ(c.observed_reward[2], 1.2) << "the controller sees what the step earned";
}

TEST(RunEpisode, AFallEndsTheEpisodeKeepsItsStepAndZeroesEveryRewardButIsNoFault) {
  ScriptedEnv env(/*fault_at=*/3, StepEnd::Fell);
  Counting c;
  const EpisodeRun run = runEpisode(env, c, 10, 0);
  ASSERT_EQ(run.episode.length(), 4) << "the step that fell is kept";
  EXPECT_FALSE(run.episode.faulted) << "the fault rule does not count falls";
  EXPECT_TRUE(run.episode.fell);
  EXPECT_EQ(run.last_end, StepEnd::Fell);
  EXPECT_EQ(run.episode.rewards.cwiseAbs().sum(), 0.0) << "a fallen episode is worth 0";
  ASSERT_EQ(c.observed_reward.size(), 4u);
  EXPECT_DOUBLE_EQ(c.observed_reward[1], 1.1) << "the controller sees what the steps earned";
}

TEST(RunEpisode, AnObserverSeesEachStepAndMayEndTheEpisodeWithoutAFault) {
  struct Stop final : EpisodeObserver {
    int started_calls = 0;
    std::vector<int> ts;
    void started(const Eigen::VectorXd&) override { ++started_calls; }
    bool stepped(int t, const Eigen::VectorXd&, const Eigen::VectorXd&, const StepResult& r) override {
      ts.push_back(t);
      EXPECT_GT(r.reward, 0.0) << "the observer sees the rewards as earned";
      return t < 3;
    }
  } stop;
  ScriptedEnv env(/*fault_at=*/7);
  Counting c;
  const EpisodeRun run = runEpisode(env, c, 100, 0, &stop);
  EXPECT_EQ(stop.started_calls, 1);
  EXPECT_EQ(stop.ts, (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(run.episode.length(), 4);
  EXPECT_FALSE(run.episode.faulted);
  EXPECT_DOUBLE_EQ(run.episode.rewards(3), 1.3) << "an observer's stop keeps the rewards";
}

TEST(RunEpisode, StorageGrowsPastItsFirstBlock) {
  ScriptedEnv env;
  SequenceController replay(Eigen::MatrixXd::Constant(1, 1, 0.5));
  const EpisodeRun run = runEpisode(env, replay, 10000, 0);
  ASSERT_EQ(run.episode.length(), 10000);
  EXPECT_EQ(run.episode.observations.cols(), 10000);
  EXPECT_DOUBLE_EQ(run.episode.observations(0, 9999), 99.99);
  EXPECT_DOUBLE_EQ(run.episode.rewards.sum(), 15000.0);
}

TEST(RunEpisode, ZeroStepsOnlyResets) {
  ScriptedEnv env;
  Counting c;
  const EpisodeRun run = runEpisode(env, c, 0, 9);
  EXPECT_EQ(run.episode.length(), 0);
  EXPECT_EQ(env.resets, 1);
  EXPECT_EQ(env.totalSteps(), 0u);
  EXPECT_THROW(runEpisode(env, c, -1, 0), std::invalid_argument);
}

TEST(RunEpisode, AnActionOfTheWrongSizeIsRefused) {
  ScriptedEnv env;
  SequenceController two(Eigen::MatrixXd::Zero(2, 3));
  EXPECT_THROW(runEpisode(env, two, 3, 0), std::invalid_argument);
}

TEST(SequenceController, ReplaysItsColumnsThenHoldsTheLast) {
  Eigen::MatrixXd a(1, 3);
  a << 0.1, 0.2, 0.3;
  ScriptedEnv env;
  SequenceController replay(a);
  const EpisodeRun run = runEpisode(env, replay, 5, 0);
  EXPECT_EQ(run.episode.actions, (Eigen::MatrixXd(1, 5) << 0.1, 0.2, 0.3, 0.3, 0.3).finished());
  EXPECT_THROW(SequenceController(Eigen::MatrixXd(1, 0)), std::invalid_argument);
}

TEST(RunGait, IsTheEpisodeLoopWithTheGaitAsController) {
  ScriptedEnv env(/*fault_at=*/4);
  KeyframeGait gait({Eigen::VectorXd::Constant(1, 0.2), Eigen::VectorXd::Constant(1, 0.8)});
  const GaitRun run = runGait(env, gait, 3);
  EXPECT_EQ(run.steps, 3);
  EXPECT_DOUBLE_EQ(run.mean_reward, (1.2 + 1.8 + 1.2) / 3) << "each step Reached: next keyframe";
  EXPECT_DOUBLE_EQ(run.sim_seconds, 0.75);
  const GaitRun faulted = runGait(env, gait, 10);
  EXPECT_TRUE(faulted.faulted);
  EXPECT_EQ(faulted.steps, 5);
  EXPECT_EQ(faulted.mean_reward, 0.0);
}

}  // namespace
}  // namespace crawler::env
