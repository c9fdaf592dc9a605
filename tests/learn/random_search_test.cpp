// Random search as a learning method (learn/methods/random_search.hpp): its draws by their
// moments, its best as the argmax of what it was told, and through learn::Learner its budget
// spent in whole batches (the generic contracts, resume, threads and the budget cap, are the
// AllMethods tests of learner_test.cpp and the robots tests).
#include "crawler/learn/methods/random_search.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/learner.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

const policy::PolicyShape kToy{2, 2};  // 10 parameters

core::Episode episodeWorth(double reward_per_step, int steps) {
  core::Episode h;
  h.observations = Eigen::MatrixXd::Zero(2, steps);
  h.actions = Eigen::MatrixXd::Zero(2, steps);
  h.rewards = Eigen::VectorXd::Constant(steps, reward_per_step);
  return h;
}

TEST(RandomSearch, DrawsEveryParameterFromTheZeroMeanNormalOfItsSpread) {
  RandomSearchSettings s;
  s.candidates = 50;
  s.init_stddev = 3.0;
  RandomSearch rs(s, kToy);
  core::Rng rng(5);
  double sum = 0.0, sum2 = 0.0, n = 0.0;
  for (int batch = 0; batch < 40; ++batch) {
    const std::vector<EpisodeRequest> req = rs.ask(rng);
    ASSERT_EQ(req.size(), 50u);
    for (const EpisodeRequest& r : req) {
      ASSERT_EQ(r.steps, 20);
      for (Eigen::Index k = 0; k < r.parameters.size(); ++k) {
        sum += r.parameters(k);
        sum2 += r.parameters(k) * r.parameters(k);
        n += 1.0;
      }
    }
    std::vector<core::Episode> eps(50, episodeWorth(0.0, 20));
    rs.tell(eps, rng);
  }
  // 20,000 draws: the mean's standard error is 3 / sqrt(20000) = 0.021, the sd's about 0.015
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.1);
  EXPECT_NEAR(sd, 3.0, 0.075);
}

TEST(RandomSearch, KeepsTheFirstOfTheHighestValuedPolicyAcrossBatches) {
  RandomSearchSettings s;
  s.candidates = 4;
  s.episodes = 2;  // a policy's value is the mean of its two episodes
  RandomSearch rs(s, kToy);
  core::Rng rng(9);
  EXPECT_TRUE(std::isnan(rs.bestValue()));
  EXPECT_EQ(rs.nextIterationSteps(), 4u * 2u * 20u);
  std::vector<EpisodeRequest> req = rs.ask(rng);
  ASSERT_EQ(req.size(), 8u);
  EXPECT_EQ(req[0].parameters, req[1].parameters);  // candidate 0's episodes first
  // values 0.5, 2.0, 2.0, 1.0 (candidate 1 and 2 tie: the first is kept)
  const double rewards[8] = {0.0, 1.0, 1.0, 3.0, 2.0, 2.0, 1.0, 1.0};
  std::vector<core::Episode> eps;
  for (double r : rewards) eps.push_back(episodeWorth(r, 20));
  rs.tell(eps, rng);
  EXPECT_EQ(rs.best(), req[2].parameters);
  EXPECT_DOUBLE_EQ(rs.bestValue(), 2.0);
  ASSERT_EQ(rs.diagnostics().size(), 1u);
  EXPECT_DOUBLE_EQ(rs.diagnostics()[0].value, (0.5 + 2.0 + 2.0 + 1.0) / 4);
  // a worse batch keeps it; a better one replaces it
  const Eigen::VectorXd kept = rs.best();
  rs.ask(rng);
  rs.tell(std::vector<core::Episode>(8, episodeWorth(1.5, 20)), rng);
  EXPECT_EQ(rs.best(), kept);
  req = rs.ask(rng);
  std::vector<core::Episode> better(8, episodeWorth(0.0, 20));
  better[6] = better[7] = episodeWorth(2.5, 20);
  rs.tell(better, rng);
  EXPECT_EQ(rs.best(), req[6].parameters);
  EXPECT_DOUBLE_EQ(rs.bestValue(), 2.5);
  // a batch told with the wrong number of episodes is a programming error
  rs.ask(rng);
  EXPECT_THROW(rs.tell(std::vector<core::Episode>(3, episodeWorth(0.0, 20)), rng),
               std::logic_error);
}

TEST(RandomSearch, AsALearnerItSpendsItsBudgetInBatchesAndReportsItsBest) {
  LearnerConfig c = testing::toyConfig("random-search");
  env::ToyCrawlerEnv e;
  Learner l(c, kToy, 3);
  l.run(e, 2000);  // 10 batches of 10 x 20 steps
  EXPECT_EQ(l.iterations(), 10u);
  EXPECT_EQ(l.envSteps(), 2000u);
  EXPECT_EQ(l.episodes(), 100u);
  ASSERT_FALSE(l.records().empty());
  EXPECT_TRUE(std::isfinite(l.bestValue()));
  EXPECT_GT(l.bestValue(), 0.0);  // the best of 100 random policies moves the toy crawler
}

}  // namespace
}  // namespace crawler::learn
