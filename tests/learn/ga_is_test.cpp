// GA-IS: MggGa with the pool valuation (Shelton or per-decision importance sampling).
#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/is/per_decision.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

using testing::toyConfig;
const policy::PolicyShape kToy{2, 2};

MggGa& gaOf(Learner& l) {
  return l.algorithmAs<MggGa>();
}
const PoolValuation& poolOf(Learner& l) {
  return gaOf(l).valuationAs<PoolValuation>();
}

TEST(GaIs, GenerationChargesTwoEpisodesAndReportsChildren) {
  const LearnerConfig c = toyConfig("ga-is");
  Learner l(c, kToy, 5);
  std::vector<GenerationInfo> gens;
  gaOf(l).setGenerationObserver([&](const GenerationInfo& g) { gens.push_back(g); });
  env::ToyCrawlerEnv e;
  l.run(e, 600, {}, 1);  // initialisation: N episodes of M steps
  EXPECT_EQ(l.envSteps(), 600u);
  EXPECT_TRUE(gaOf(l).initialised());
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
  const auto members = gaOf(l).memberEstimates();
  for (int j = 0; j < poolOf(l).pool().size(); ++j)
    EXPECT_EQ(poolOf(l).estimate(poolOf(l).pool().theta(j)).value, members[std::size_t(j)].value);
}

TEST(GaIs, PoolMatchesFullRecomputationAfterARun) {
  Learner l(toyConfig("ga-is"), kToy, 6);
  env::ToyCrawlerEnv e;
  l.run(e, 4000);
  const Eigen::MatrixXd full = poolOf(l).pool().recomputeMatrix();
  EXPECT_EQ(poolOf(l).pool().logLikelihoods(), full);
  const Eigen::VectorXd mix = poolOf(l).pool().recomputeLogMixtures();
  for (int i = 0; i < poolOf(l).pool().size(); ++i)
    EXPECT_NEAR(poolOf(l).pool().logMixture(i), mix(i), 1e-12 * std::max(1.0, std::abs(mix(i))));
  // every slot's episode was produced by its own policy: the diagonal is finite
  for (int i = 0; i < poolOf(l).pool().size(); ++i) EXPECT_TRUE(std::isfinite(full(i, i)));
}

TEST(GaIs, BeatsRandomSearchWithTheSameBudgetOnTheToyCrawler) {
  // The true values (50 episodes) of the learner's best and of the best of random search with
  // the same budget (learn/test_util.hpp), averaged over 6 seeds of 12,000 steps. Measured over
  // seeds 0-39: learnt 0.244 per step (sd 0.102 per seed), random search 0.047 (0.027), the
  // difference 0.198 (0.107); over seeds 0-5 0.232. The margin, 0.06 per step (12 % of the
  // optimum 0.5), is what a mean of 6 seeds drawn from those 40 fell below in 0.1 % of bootstrap
  // draws; a GA that keeps its initial population's best stays below random search (-0.015).
  const auto [learnt, random] = testing::learntAndRandomOnToy(toyConfig("ga-is"), kToy, 12000, 6);
  EXPECT_GE(learnt - random, 0.06) << "random search " << random << ", learnt " << learnt;
}

LearnerConfig perDecisionConfig() {
  LearnerConfig c = toyConfig("ga-is");
  c.set("estimator", "per-decision");
  return c;
}

TEST(GaIs, PerDecisionValuesChildrenWithThePerDecisionMixture) {
  Learner l(perDecisionConfig(), kToy, 8);
  std::vector<GenerationInfo> gens;
  std::vector<std::vector<is::Estimate>> recomputed;
  gaOf(l).setGenerationObserver([&](const GenerationInfo& g) {
    gens.push_back(g);
    const is::PerDecisionMixture pd(poolOf(l).pool());  // the pool before the survivors' episodes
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
  const auto members = gaOf(l).memberEstimates();
  const is::PerDecisionMixture pd(poolOf(l).pool());
  for (int j = 0; j < poolOf(l).pool().size(); ++j) {
    EXPECT_EQ(members[std::size_t(j)].value, pd.member(j).value);
    EXPECT_NE(members[std::size_t(j)].value, poolOf(l).pool().sheltonMember(j).value);
  }
}

TEST(GaIs, PerDecisionResumesExactly) {
  const LearnerConfig c = perDecisionConfig();
  env::ToyCrawlerEnv e1, e2, e3;
  Learner whole(c, kToy, 9);
  whole.run(e1, 7000);
  auto first = makeLearner(c, kToy, 9);
  first->run(e2, 7000, {}, 40);
  const std::string path = testing::tempPath("per_decision_resume.ckpt");
  first->save(path);
  auto resumed = Learner::load(path);
  EXPECT_EQ(resumed->config().settingsAs<GaIsSettings>().estimator, "per-decision");
  resumed->run(e3, 7000);
  EXPECT_EQ(whole.serialize(), resumed->serialize());
}

// The box (GaSettings::bound): every initial policy and every child is clipped into it, the
// bound is reached (the initial N(0, 2^2) draws pass 1 often), the run resumes bit for bit with
// the bound read back from the checkpoint, and a box takes other steps than none.
TEST(GaIs, TheBoxHoldsEveryPolicyTheGaMakesAndResumesExactly) {
  LearnerConfig c = toyConfig("ga-is");
  c.set("bound", 1.0);
  env::ToyCrawlerEnv e1, e2, e3, e4;
  Learner whole(c, kToy, 3);
  std::size_t children = 0;
  bool at_bound = false;
  const auto inBox = [&](const Eigen::VectorXd& t) {
    EXPECT_LE(t.cwiseAbs().maxCoeff(), 1.0);
    at_bound = at_bound || t.cwiseAbs().maxCoeff() == 1.0;
  };
  gaOf(whole).setGenerationObserver([&](const GenerationInfo& g) {
    for (const Eigen::VectorXd& t : g.children) inBox(t);
    children += g.children.size();
  });
  for (const Eigen::VectorXd& t : gaOf(whole).population()) inBox(t);
  whole.run(e1, 3000);
  EXPECT_EQ(children, 10u * (3000u - 600u) / 40u);
  for (const Eigen::VectorXd& t : gaOf(whole).population()) inBox(t);
  EXPECT_TRUE(at_bound);

  auto first = makeLearner(c, kToy, 3);
  first->run(e2, 3000, {}, 30);
  const std::string path = testing::tempPath("box_resume.ckpt");
  first->save(path);
  auto resumed = Learner::load(path);
  EXPECT_EQ(resumed->config().settingsAs<GaIsSettings>().bound, 1.0);
  resumed->run(e3, 3000);
  EXPECT_EQ(whole.serialize(), resumed->serialize());

  Learner open(toyConfig("ga-is"), kToy, 3);
  open.run(e4, 3000);
  EXPECT_NE(gaOf(open).population().front(), gaOf(whole).population().front());
}

TEST(GaIs, PerDecisionBeatsRandomSearchWithTheSameBudgetOnTheToyCrawler) {
  // As above with the per-decision estimator, 5 seeds of 7,000 steps. Measured over seeds 0-39:
  // learnt 0.215 per step (sd 0.092 per seed), random search 0.042 (0.025), the difference 0.173
  // (0.099); over seeds 0-4 0.188. The margin, 0.05 per step (10 % of the optimum), is what a
  // mean of 5 seeds fell below in 0.2 % of bootstrap draws. (This was one seed's bare '>' at the
  // end of the resume test above.)
  const auto [learnt, random] = testing::learntAndRandomOnToy(perDecisionConfig(), kToy, 7000, 5);
  EXPECT_GE(learnt - random, 0.05) << "random search " << random << ", learnt " << learnt;
}

TEST(GaIs, NeedsFewerEnvStepsThanNaiveGa) {
  // same GA, same seeds, same threshold; GA-IS values children without env steps
  double ga_is = 0.0, naive = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    LearnerConfig ci = toyConfig("ga-is"), cn = toyConfig("naive-ga");
    Learner li(ci, kToy, seed);
    Learner ln(cn, kToy, seed);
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
