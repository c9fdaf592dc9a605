// Helpers shared by the learn tests.
#pragma once

#include <cstdio>
#include <string>

#include <limits>
#include <utility>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::learn::testing {

// Small, fast configuration on the toy crawler.
inline LearnerConfig toyConfig(const std::string& method) {
  LearnerConfig c(method);
  c.eval.every = 500;
  c.eval.episodes = 5;
  if (method == "sga")
    c.set("sga_rate", 0.1);  // tuned for the toy tasks (rewards in [0, 1];
                             // the crawler's: 0.01)
  if (method == "cem") {     // rounds of 10 x 2 x 20 = 400 env steps (search's: 4000)
    c.set("population", 10);
    c.set("episodes", 2);
  }
  return c;
}

// Random search with a learner's budget, the baseline a learner must beat to have learnt
// anything: policies drawn as the GA draws its initial population (parameters ~ N(0, s^2)), one
// episode of `steps` steps each until `budget` env steps are spent; the best by its episode's
// value. (Best-of-N beats the population mean with no learning at all, so that is no baseline.)
inline Eigen::VectorXd randomSearchBest(env::Env& env, const policy::PolicyShape& shape,
                                        std::uint64_t budget, int steps, double init_stddev,
                                        std::uint64_t seed) {
  core::Rng rng(seed);
  Eigen::VectorXd best;
  double best_value = -std::numeric_limits<double>::infinity();
  for (std::uint64_t used = 0; used + std::uint64_t(steps) <= budget;) {
    Eigen::VectorXd theta(shape.parameterCount());
    for (Eigen::Index k = 0; k < theta.size(); ++k)
      theta(k) = init_stddev * core::standardNormal(rng);
    const core::Episode e =
        runEpisode(env, policy::SigmoidGaussianPolicy(shape, theta), steps, rng(), rng);
    used += std::uint64_t(e.length());
    if (e.meanReward() > best_value) {
      best_value = e.meanReward();
      best = theta;
    }
  }
  return best;
}

// The true value of a policy: the mean of `episodes` episodes on a stream of its own.
inline double trueValue(env::Env& env, const policy::PolicyShape& shape,
                        const Eigen::VectorXd& theta, int episodes, int steps, std::uint64_t seed) {
  core::Rng rng(seed);
  return runEpisodes(env, policy::SigmoidGaussianPolicy(shape, theta), episodes, steps, rng).mean();
}

// The toy crawler's best cycle earns 0.5 per step (env/toy_env.hpp); a uniformly random policy 0.
constexpr double kToyOptimum = 0.5;

// A method against random search on the toy crawler, both with `budget` env steps (20-step
// episodes), averaged over seeds 0..seeds-1: {learnt, random}, true values over 50 episodes.
// Prints every seed's pair and the means.
inline std::pair<double, double> learntAndRandomOnToy(const LearnerConfig& c,
                                                      const policy::PolicyShape& shape,
                                                      std::uint64_t budget, int seeds) {
  double learnt = 0.0, random = 0.0;
  for (std::uint64_t seed = 0; seed < std::uint64_t(seeds); ++seed) {
    Learner l(c, shape, seed);
    env::ToyCrawlerEnv e;
    l.run(e, budget);
    const double v = trueValue(e, shape, l.bestParameters(), 50, 20, 100 + seed);
    const Eigen::VectorXd r = randomSearchBest(e, shape, budget, 20, 2.0, 200 + seed);
    const double rv = trueValue(e, shape, r, 50, 20, 300 + seed);
    std::printf("  seed %llu: random search %.3f, learnt %.3f\n",
                static_cast<unsigned long long>(seed), rv, v);
    learnt += v / seeds;
    random += rv / seeds;
  }
  std::printf("  toy crawler, %s, %llu steps: random search %.3f, learnt %.3f, difference %.3f "
              "per step (true values, mean of %d seeds)\n",
              c.method().c_str(), static_cast<unsigned long long>(budget), random, learnt,
              learnt - random, seeds);
  return {learnt, random};
}

inline std::string tempPath(const std::string& name) {
  return std::string(CRAWLER_BINARY_DIR) + "/learn_test_" + name;
}

}  // namespace crawler::learn::testing
