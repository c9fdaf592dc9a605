#include "crawler/learn/rollout.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "crawler/env/toy_env.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::learn {
namespace {

// Faults on its third step.
class FaultyEnv : public env::ToyCrawlerEnv {
 public:
  env::StepResult step(const Eigen::VectorXd& a) override {
    env::StepResult r = ToyCrawlerEnv::step(a);
    if (++n_ == 3) {
      r.end = env::StepEnd::Fault;
      r.reward = 0.0;
    }
    return r;
  }

 private:
  int n_ = 0;
};

TEST(Rollout, RecordsObservationsActionsRewards) {
  env::ToyCrawlerEnv e;
  const policy::SigmoidGaussianPolicy p({2, 2}, Eigen::VectorXd::Zero(10));
  core::Rng rng(3);
  const core::Episode ep = runEpisode(e, p, 20, 99, rng);
  ASSERT_EQ(ep.length(), 20);
  EXPECT_EQ(ep.observations.cols(), 20);
  EXPECT_EQ(ep.actions.rows(), 2);
  EXPECT_FALSE(ep.faulted);
  // the state of the toy crawler is the previous action
  for (int t = 1; t < 20; ++t) EXPECT_EQ(ep.observations.col(t), ep.actions.col(t - 1));
  core::Rng rng2(3);
  const core::Episode again = runEpisode(e, p, 20, 99, rng2);
  EXPECT_EQ(again.actions, ep.actions);
  EXPECT_EQ(again.rewards, ep.rewards);
}

TEST(Rollout, FaultEndsTheEpisodeEarly) {
  FaultyEnv e;
  const policy::SigmoidGaussianPolicy p({2, 2}, Eigen::VectorXd::Zero(10));
  core::Rng rng(4);
  const core::Episode ep = runEpisode(e, p, 20, 1, rng);
  EXPECT_TRUE(ep.faulted);
  EXPECT_EQ(ep.length(), 3);
  EXPECT_EQ(ep.actions.cols(), 3);
}

TEST(Rollout, ShapeMismatchIsAnError) {
  env::ToyCrawlerEnv e;
  const policy::SigmoidGaussianPolicy p({3, 2}, Eigen::VectorXd::Zero(14));
  core::Rng rng(5);
  EXPECT_THROW(runEpisode(e, p, 5, 1, rng), std::invalid_argument);
}

// The stream layout of rollout.hpp, spelt out: every episode's reset seed and action seed first,
// in order, then each episode on its own action stream.
TEST(Rollout, RunEpisodesDrawsEverySeedFirstThenEachEpisodeOnItsOwnStream) {
  env::ToyCrawlerEnv e;
  Eigen::VectorXd theta(10);
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta(i) = 0.3 * double(i) - 1.0;
  const policy::SigmoidGaussianPolicy p({2, 2}, theta);
  core::Rng rng(11);
  const EpisodeValues v = runEpisodes(e, p, 4, 7, rng);

  core::Rng expect(11);
  std::uint64_t seeds[4][2];
  for (auto& s : seeds) {
    s[0] = expect();
    s[1] = expect();
  }
  ASSERT_EQ(v.values.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    core::Rng actions(seeds[k][1]);
    EXPECT_EQ(v.values[std::size_t(k)], runEpisode(e, p, 7, seeds[k][0], actions).meanReward());
  }
  EXPECT_EQ(rng(), expect()) << "the caller's stream moves by two draws per episode";
  EXPECT_EQ(v.env_steps, 28u);
}

// A pool of any size gives the values of the serial loop, in episode order.
TEST(Rollout, EnvPoolsOfEveryThreadCountGiveTheSameValues) {
  const policy::SigmoidGaussianPolicy p({2, 2}, Eigen::VectorXd::LinSpaced(10, -2.0, 2.0));
  env::ToyCrawlerEnv serial_env;
  core::Rng r0(5);
  const EpisodeValues serial = runEpisodes(serial_env, p, 23, 20, r0);
  const std::uint64_t after = r0();
  for (int threads : {1, 2, 3, 8}) {
    env::ToyCrawlerEnv first;
    std::atomic<int> made{0};
    EnvPool pool(
        first,
        [&] {
          ++made;
          return std::make_unique<env::ToyCrawlerEnv>();
        },
        threads);
    EXPECT_EQ(pool.parallel(), threads > 1);
    core::Rng r(5);
    const EpisodeValues v = runEpisodes(pool, p, 23, 20, r);
    EXPECT_EQ(v.values, serial.values) << threads << " threads";
    EXPECT_EQ(v.env_steps, serial.env_steps);
    EXPECT_EQ(r(), after);
    EXPECT_LE(made.load(), std::max(threads - 1, 0)) << "at most one env per worker";
  }
}

// Two jobs of a 2-thread pool are in flight at once, on two Envs: each waits (up to 20 s, for a
// loaded machine) until the other has started.
TEST(Rollout, EnvPoolRunsJobsAtOnceOnEnvsOfTheirOwn) {
  env::ToyCrawlerEnv first;
  EnvPool pool(first, [] { return std::make_unique<env::ToyCrawlerEnv>(); }, 2);
  std::atomic<int> started{0};
  std::atomic<bool> together{true};
  env::Env* used[2] = {nullptr, nullptr};
  pool.forEach(2, [&](env::Env& e, std::size_t i) {
    used[i] = &e;
    ++started;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (started.load() < 2)
      if (std::chrono::steady_clock::now() > until) {
        together = false;
        return;
      }
  });
  EXPECT_TRUE(together.load()) << "the second job did not start while the first ran";
  EXPECT_NE(used[0], used[1]);
}

TEST(Rollout, EnvPoolRethrowsAJobsException) {
  env::ToyCrawlerEnv first;
  EnvPool pool(
      first, [] { return std::make_unique<env::ToyCrawlerEnv>(); }, 2);
  EXPECT_THROW(pool.forEach(10,
                            [](env::Env&, std::size_t i) {
                              if (i == 7) throw std::runtime_error("job 7");
                            }),
               std::runtime_error);
  // and stays usable
  std::atomic<int> n{0};
  pool.forEach(10, [&](env::Env&, std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 10);
  EXPECT_THROW(EnvPool(first, {}, -1), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::learn
