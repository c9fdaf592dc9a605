#include "crawler/learn/ga_is.hpp"

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/is/per_decision.hpp"
#include "crawler/learn/naive_ga.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

TEST(GaIs, GenerationChargesTwoEpisodesAndReportsChildren) {
  const LearnerConfig c = toyConfig(Method::GaIs);
  GaIsLearner l(c, kToy, 5);
  std::vector<GenerationInfo> gens;
  l.setGenerationObserver([&](const GenerationInfo& g) { gens.push_back(g); });
  env::ToyCrawlerEnv e;
  l.run(e, 600, {}, 1);  // initialisation: N episodes of M steps
  EXPECT_EQ(l.envSteps(), 600u);
  EXPECT_TRUE(l.initialised());
  l.run(e, 10000, {}, 4);
  EXPECT_EQ(l.envSteps(), 600u + 4 * 2 * 20);
  ASSERT_EQ(gens.size(), 4u);
  for (const GenerationInfo& g : gens) {
    EXPECT_EQ(g.children.size(), 10u);
    ASSERT_EQ(g.child_estimates.size(), 10u);
    for (const auto& est : g.child_estimates) {
      EXPECT_TRUE(std::isfinite(est.value));
      EXPECT_GE(est.ess, 1.0 - 1e-12);
      EXPECT_LE(est.ess, 30.0 + 1e-9);
    }
    EXPECT_NE(g.parents[0], g.parents[1]);
    EXPECT_NE(g.survivors.best, g.survivors.second);
  }
  // the accessor a Figure-6 experiment uses reproduces the generation's IS values while the
  // pool is unchanged: check on a fresh valuation of the current population
  const auto members = l.memberEstimates();
  for (int j = 0; j < l.pool().size(); ++j)
    EXPECT_EQ(l.estimate(l.pool().theta(j)).value, members[std::size_t(j)].value);
}

TEST(GaIs, PoolMatchesFullRecomputationAfterARun) {
  GaIsLearner l(toyConfig(Method::GaIs), kToy, 6);
  env::ToyCrawlerEnv e;
  l.run(e, 4000);
  const Eigen::MatrixXd full = l.pool().recomputeMatrix();
  EXPECT_EQ(l.pool().logLikelihoods(), full);
  const Eigen::VectorXd mix = l.pool().recomputeLogMixtures();
  for (int i = 0; i < l.pool().size(); ++i)
    EXPECT_NEAR(l.pool().logMixture(i), mix(i), 1e-12 * std::max(1.0, std::abs(mix(i))));
  // every slot's episode was produced by its own policy: the diagonal is finite
  for (int i = 0; i < l.pool().size(); ++i) EXPECT_TRUE(std::isfinite(full(i, i)));
}

TEST(GaIs, ImprovesTheToyCrawlerFromARandomStart) {
  double gain = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    GaIsLearner l(toyConfig(Method::GaIs), kToy, seed);
    env::ToyCrawlerEnv e;
    l.run(e, 7000);
    gain += l.records().back().eval_mean - l.records().front().eval_mean;
  }
  // random policies earn ~0; the best 4-step gait 0.5. Measured gain per seed 0.08-0.24.
  EXPECT_GT(gain / 3, 0.06);
}

LearnerConfig perDecisionConfig() {
  LearnerConfig c = toyConfig(Method::GaIs);
  c.ga.estimator = Estimator::PerDecision;
  return c;
}

TEST(GaIs, PerDecisionValuesChildrenWithThePerDecisionMixture) {
  GaIsLearner l(perDecisionConfig(), kToy, 8);
  std::vector<GenerationInfo> gens;
  std::vector<std::vector<is::Estimate>> recomputed;
  l.setGenerationObserver([&](const GenerationInfo& g) {
    gens.push_back(g);
    const is::PerDecisionMixture pd(l.pool());  // the pool before the survivors' episodes
    std::vector<is::Estimate> v;
    for (const auto& c : g.children) v.push_back(pd.estimate(c));
    recomputed.push_back(v);
  });
  env::ToyCrawlerEnv e;
  l.run(e, 600 + 5 * 40);
  ASSERT_EQ(gens.size(), 5u);
  for (std::size_t k = 0; k < gens.size(); ++k)
    for (std::size_t c = 0; c < gens[k].children.size(); ++c) {
      EXPECT_EQ(gens[k].child_estimates[c].value, recomputed[k][c].value);
      // a different estimator than the whole-episode one
      EXPECT_TRUE(std::isfinite(gens[k].child_estimates[c].value));
    }
  const auto members = l.memberEstimates();
  const is::PerDecisionMixture pd(l.pool());
  for (int j = 0; j < l.pool().size(); ++j) {
    EXPECT_EQ(members[std::size_t(j)].value, pd.member(j).value);
    EXPECT_NE(members[std::size_t(j)].value, l.pool().sheltonMember(j).value);
  }
}

TEST(GaIs, PerDecisionResumesExactlyAndImprovesTheToyCrawler) {
  const LearnerConfig c = perDecisionConfig();
  env::ToyCrawlerEnv e1, e2, e3;
  GaIsLearner whole(c, kToy, 9);
  whole.run(e1, 7000);
  auto first = makeLearner(c, kToy, 9);
  first->run(e2, 7000, {}, 40);
  const std::string path = testing::tempPath("per_decision_resume.ckpt");
  first->save(path);
  auto resumed = Learner::load(path);
  EXPECT_EQ(resumed->config().ga.estimator, Estimator::PerDecision);
  resumed->run(e3, 7000);
  EXPECT_EQ(whole.serialize(), resumed->serialize());
  EXPECT_GT(whole.records().back().eval_mean - whole.records().front().eval_mean, 0.06);
}

TEST(GaIs, NeedsFewerEnvStepsThanNaiveGa) {
  // same GA, same seeds, same threshold; GA-IS values children without env steps
  double ga_is = 0.0, naive = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    LearnerConfig ci = toyConfig(Method::GaIs), cn = toyConfig(Method::NaiveGa);
    GaIsLearner li(ci, kToy, seed);
    NaiveGaLearner ln(cn, kToy, seed);
    env::ToyCrawlerEnv ei, en;
    // env steps of the first record at or above the threshold; 2x the steps run if none
    auto first = [](const Learner& l, double thr) {
      for (const Record& r : l.records())
        if (r.eval_mean >= thr) return double(r.env_steps);
      return 2.0 * double(l.envSteps());
    };
    auto reached = [](const Learner& l, double thr) {
      for (const Record& r : l.records())
        if (r.eval_mean >= thr) return true;
      return false;
    };
    while (li.envSteps() < 12000 && !reached(li, 0.07)) li.run(ei, li.envSteps() + 600);
    ln.run(en, 12000);
    ga_is += first(li, 0.07);
    naive += first(ln, 0.07);
  }
  // measured (6 seeds): GA-IS ~5300 steps on average, naive GA > 20000
  EXPECT_LT(ga_is * 2.0, naive) << "GA-IS " << ga_is / 3 << " naive " << naive / 3;
}

}  // namespace
}  // namespace crawler::learn
