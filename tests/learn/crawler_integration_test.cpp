// GA-IS on the Bullet crawler (robots/crawler.urdf): short runs beat random search with the same
// budget by a margin. The only learn test that needs Bullet; about 12 s in a Release build.
// (At 3,000 steps a run's outcome varies too much for a margin in CI time: GA-IS 0.94 cm/step,
// sd 0.67 per seed over 22 seeds, a quarter of them below 0.5, against random search's 0.41.)
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/core/stats.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

constexpr std::uint64_t kBudget = 6000;
// Random search with kBudget env steps on the Bullet crawler (testing::randomSearchBest, its
// best valued over 50 episodes): 0.51 cm/step, sd 0.31 per run, over 20 runs (measured by
// DISABLED_RandomSearchBaseline below; one run's best ranged from -0.09 to 0.89).
constexpr double kRandomSearch = 0.51;

std::shared_ptr<const robot::RobotModel> crawlerModel() {
  return std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
}

TEST(CrawlerIntegration, ShortGaIsRunBeatsRandomSearchWithTheSameBudget) {
  env::CrawlerEnv e(crawlerModel());
  const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size()};
  ASSERT_EQ(shape.parameterCount(), 14);
  LearnerConfig c;  // paper defaults: N = 30, M = 20, C = 10
  c.eval.every = 100000;
  c.eval.episodes = 1;
  // The true value (50 episodes) of the learner's best, averaged over 4 seeds. Measured over
  // seeds 0-15: 1.58 cm/step, sd 0.88 per seed, the lowest 0.68; over seeds 0-3 1.81. The margin,
  // 0.20 cm/step above random search (a mean of 0.71), is what a mean of 4 seeds fell below in
  // 0.02 % of bootstrap draws from those 16. A GA that stops after its initial population
  // (its best 0.34, sd 0.22) passes it in 0.01 % of draws, a typical random policy (0.05) never.
  const int seeds = 4;
  double learnt = 0.0;
  for (int s = 0; s < seeds; ++s) {
    Learner l(c, shape, std::uint64_t(s));
    l.run(e, kBudget);
    const double v =
        testing::trueValue(e, shape, l.bestParameters(), 50, 20, 2000 + std::uint64_t(s));
    std::printf("  seed %d: GA-IS %.3f cm/step\n", s, v);
    learnt += v / seeds;
  }
  std::printf("  crawler, %llu steps: GA-IS %.3f cm/step (mean of %d seeds), random search %.2f\n",
              static_cast<unsigned long long>(kBudget), learnt, seeds, kRandomSearch);
  EXPECT_GE(learnt, kRandomSearch + 0.20) << "random search " << kRandomSearch << ", GA-IS " << learnt;
}

// Re-measures kRandomSearch (run with --gtest_also_run_disabled_tests): 20 runs of random search
// with kBudget steps, each run's best valued over 50 episodes.
TEST(CrawlerIntegration, DISABLED_RandomSearchBaseline) {
  env::CrawlerEnv e(crawlerModel());
  const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size()};
  std::vector<double> values;
  for (std::uint64_t s = 0; s < 20; ++s) {
    const Eigen::VectorXd r = testing::randomSearchBest(e, shape, kBudget, 20, 2.0, 3000 + s);
    values.push_back(testing::trueValue(e, shape, r, 50, 20, 4000 + s));
    std::printf("  run %llu: random search %.3f cm/step\n", static_cast<unsigned long long>(s),
                values.back());
  }
  const double m = core::mean(values);
  std::printf("  random search, %llu steps: %.3f cm/step, sd %.3f per run (%zu runs)\n",
              static_cast<unsigned long long>(kBudget), m, core::sampleStddev(values, m),
              values.size());
}

// Every method on the Bullet crawler, its episodes on 1 and on 2 threads: the same run bit for
// bit (every CrawlerEnv of the pool built from the one shared model).
TEST(CrawlerIntegration, EveryMethodIsBitIdenticalOnOneAndTwoThreads) {
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  const env::EnvFactory make = [model] { return std::make_unique<env::CrawlerEnv>(model); };
  for (const std::string& method : methodNames()) {
    LearnerConfig c(method);
    if (method == "cem") {  // rounds of 10 x 1 x 20 = 200 env steps: four of them
      c.set("population", 10);
      c.set("episodes", 1);
    }
    c.eval.every = 400;
    c.eval.episodes = 4;
    const std::uint64_t budget = 800;
    env::CrawlerEnv e1(model), e2(model);
    const policy::PolicyShape shape{e1.spaces().observation.size(), e1.spaces().action.size()};
    Learner serial(c, shape, 3, budget), parallel(c, shape, 3, budget);
    serial.run(e1, budget);
    EnvPool pool(e2, make, 2);
    parallel.run(pool, budget);
    ASSERT_EQ(serial.records().size(), parallel.records().size()) << method;
    for (std::size_t i = 0; i < serial.records().size(); ++i)
      EXPECT_TRUE(serial.records()[i] == parallel.records()[i]) << method << " record " << i;
    EXPECT_EQ(serial.bestParameters(), parallel.bestParameters()) << method;
    EXPECT_GT(serial.iterations(), 1u) << method;
  }
}

}  // namespace
}  // namespace crawler::learn
