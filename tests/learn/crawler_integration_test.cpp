// GA-IS on the Bullet crawler (robots/crawler.urdf): a short run beats its initial population.
// The only learn test that needs Bullet; about 10 s in a Release build.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "crawler/env/crawler_env.hpp"
#include "crawler/learn/ga_is.hpp"
#include "crawler/learn/rollout.hpp"

namespace crawler::learn {
namespace {

// True value of a policy: mean of `episodes` 20-step episode values on a separate stream.
double trueValue(env::Env& e, const policy::PolicyShape& shape, const Eigen::VectorXd& theta,
                 int episodes, std::uint64_t seed) {
  core::Rng rng(seed);
  const policy::GaussianPolicy p(shape, theta);
  return runEpisodes(e, p, episodes, 20, rng).mean();
}

TEST(CrawlerIntegration, ShortGaIsRunBeatsItsInitialPopulation) {
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  env::CrawlerEnv e(model);
  const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size()};
  ASSERT_EQ(shape.parameterCount(), 14);
  LearnerConfig c;  // paper defaults: N = 30, M = 20, C = 10
  c.eval.every = 100000;
  c.eval.episodes = 1;
  double initial = 0.0, final_best = 0.0;
  const int seeds = 2;
  for (int s = 0; s < seeds; ++s) {
    GaIsLearner l(c, shape, std::uint64_t(s));
    double pop = 0.0;
    for (const auto& theta : l.population())
      pop += trueValue(e, shape, theta, 10, 1000 + std::uint64_t(s));
    initial += pop / double(l.population().size());
    l.run(e, 3000);
    final_best += trueValue(e, shape, l.bestParameters(), 50, 2000 + std::uint64_t(s));
  }
  initial /= seeds;
  final_best /= seeds;
  // measured with the cm/step reward (seeds 0-3, 3000 steps): initial population mean
  // 0.59-0.68, best after the run 0.80-0.99 (ratios 1.19-1.6)
  EXPECT_GT(final_best, initial) << "initial " << initial << " final best " << final_best;
  EXPECT_GT(final_best - initial, 0.1 * std::abs(initial))
      << "initial " << initial << " final best " << final_best;
}

}  // namespace
}  // namespace crawler::learn
