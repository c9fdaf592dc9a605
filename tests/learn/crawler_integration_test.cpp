// GA-IS on the Bullet crawler (robots/crawler.urdf): a short run beats random search.
// The only learn test that needs Bullet; about 10 s in a Release build.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "crawler/env/crawler_env.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

TEST(CrawlerIntegration, ShortGaIsRunBeatsRandomSearchWithTheSameBudget) {
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  env::CrawlerEnv e(model);
  const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size()};
  ASSERT_EQ(shape.parameterCount(), 14);
  LearnerConfig c;  // paper defaults: N = 30, M = 20, C = 10
  c.eval.every = 100000;
  c.eval.episodes = 1;
  const std::uint64_t budget = 3000;
  double random_best = 0.0, final_best = 0.0;
  const int seeds = 2;
  for (int s = 0; s < seeds; ++s) {
    Learner l(c, shape, std::uint64_t(s));
    l.run(e, budget);
    final_best += testing::trueValue(e, shape, l.bestParameters(), 50, 20, 2000 + std::uint64_t(s));
    const Eigen::VectorXd r =
        testing::randomSearchBest(e, shape, budget, 20, 2.0, 3000 + std::uint64_t(s));
    random_best += testing::trueValue(e, shape, r, 50, 20, 4000 + std::uint64_t(s));
  }
  random_best /= seeds;
  final_best /= seeds;
  // measured (seeds 0 and 1, as in robots_test): random search 0.33, GA-IS 0.79 cm/step
  EXPECT_GT(final_best, random_best) << "random search " << random_best << ", GA-IS " << final_best;
}

// Every method on the Bullet crawler, its episodes on 1 and on 2 threads: the same run bit for
// bit (every CrawlerEnv of the pool built from the one shared model).
TEST(CrawlerIntegration, EveryMethodIsBitIdenticalOnOneAndTwoThreads) {
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  const env::EnvFactory make = [model] { return std::make_unique<env::CrawlerEnv>(model); };
  for (const std::string& method : methodNames()) {
    LearnerConfig c(method);
    c.eval.every = 400;
    c.eval.episodes = 4;
    const std::uint64_t budget = 800;
    env::CrawlerEnv e1(model), e2(model);
    const policy::PolicyShape shape{e1.spaces().observation.size(), e1.spaces().action.size()};
    Learner serial(c, shape, 3), parallel(c, shape, 3);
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
