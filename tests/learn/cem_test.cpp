// Tests of CEM as a learning method (learn/methods/cem.hpp) and of its one round
// (learn/search.hpp's CemState): the moments of a refit, convergence on a known quadratic, and
// through learn::Learner the exact spend of the budget, a resumed run equal to an uninterrupted
// one, 1 and 2 threads equal, and the budget reaching the method (MethodContext::budget).
#include "crawler/learn/methods/cem.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/search.hpp"
#include "test_util.hpp"

namespace crawler::learn {
namespace {

const policy::PolicyShape kToy{2, 2};

// One refit by hand: population 5, elite 2 (ceil(0.4 x 5)), smoothing 0.5.
TEST(CemState, RefitsToTheSmoothedMomentsOfTheElite) {
  CemRule rule;
  rule.population = 5;
  rule.elite_fraction = 0.4;
  rule.smoothing = 0.5;
  rule.init_stddev = 1.0;
  rule.extra_stddev = 0.0;
  CemState st(rule, Eigen::Vector2d(0.0, 0.0));
  core::Rng rng(1);
  const std::vector<Eigen::VectorXd> c = st.sample(rng, 0.0);
  ASSERT_EQ(c.size(), 5u);
  // values rank candidates 3 and 1 first
  const CemRound& r = st.refit({0.0, 2.0, -1.0, 3.0, 1.0}, 123);
  const Eigen::VectorXd em = (c[3] + c[1]) / 2;
  const Eigen::VectorXd sd = ((c[3] - em).cwiseAbs2() + (c[1] - em).cwiseAbs2()).cwiseQuotient(
      Eigen::Vector2d::Constant(2.0)).cwiseSqrt();
  EXPECT_TRUE(st.mean().isApprox(0.5 * em, 1e-14)) << st.mean().transpose();
  EXPECT_TRUE(st.stddev().isApprox(0.5 * sd + 0.5 * Eigen::Vector2d::Ones(), 1e-14));
  ASSERT_EQ(st.elite().size(), 2u);
  EXPECT_EQ(st.elite()[0], c[3]);
  EXPECT_EQ(st.elite()[1], c[1]);
  EXPECT_EQ(r.round, 1);
  EXPECT_EQ(r.env_steps, 123u);
  EXPECT_EQ(r.best, 3.0);
  EXPECT_EQ(r.elite_mean, 2.5);
  EXPECT_EQ(r.population_mean, 1.0);
  EXPECT_THROW(st.refit({1.0, 2.0}, 0), std::logic_error);
}

// -|x - c|^2 in 4 dimensions, noise-free, seed 5, 60 rounds of the defaults (init spread 2, the
// extra spread decaying to 0 at round 40): the mean ends within 1e-3 of c in every coordinate
// and the spread has collapsed below 1e-2 (measured: printed).
TEST(CemState, TheMeanConvergesToTheOptimumOfAQuadratic) {
  const Eigen::Vector4d c(1.0, -2.0, 0.5, 3.0);
  CemRule rule;
  CemState st(rule, Eigen::VectorXd::Zero(4));
  core::Rng rng(5);
  const int rounds = 60;
  for (int k = 0; k < rounds; ++k) {
    std::vector<double> v;
    for (const Eigen::VectorXd& x : st.sample(rng, double(k) / 40))  // no extra after 40
      v.push_back(-(x - c).squaredNorm());
    st.refit(v, 0);
  }
  std::printf("  quadratic: |m - c|_inf %.2g, max s %.2g after %d rounds\n",
              (st.mean() - c).cwiseAbs().maxCoeff(), st.stddev().maxCoeff(), st.rounds());
  EXPECT_LT((st.mean() - c).cwiseAbs().maxCoeff(), 1e-3) << st.mean().transpose();
  EXPECT_LT(st.stddev().maxCoeff(), 1e-2) << st.stddev().transpose();
}

LearnerConfig smallCem() {
  LearnerConfig c = testing::toyConfig("cem");  // 10 candidates x 2 episodes x 20 steps = 400
  c.eval.every = 1000;
  c.eval.episodes = 3;
  return c;
}

TEST(CemMethod, SpendsExactlyTheRoundsThatFitInTheBudget) {
  const LearnerConfig c = smallCem();
  EXPECT_EQ(firstIterationSteps(c), 400u);
  EXPECT_EQ(describeFirstIteration(c),
            "the first round (10 candidates x 2 episodes x 20 = 400 env steps)");
  for (std::uint64_t budget : {400u, 799u, 800u, 4321u}) {
    env::ToyCrawlerEnv e;
    auto l = makeLearner(c, kToy, 2, budget);
    EXPECT_TRUE(l->run(e, budget));
    // the toy env never faults: every round charges its 400 steps, none passes the budget
    EXPECT_EQ(l->envSteps(), budget / 400 * 400) << budget;
    EXPECT_EQ(l->iterations(), budget / 400) << budget;
    EXPECT_EQ(l->algorithmAs<Cem>().spentSteps(), l->envSteps());
    EXPECT_EQ(e.totalSteps(), l->envSteps() + l->evalSteps());
  }
  env::ToyCrawlerEnv e;
  EXPECT_THROW(makeLearner(c, kToy, 2, 399)->run(e, 399), std::invalid_argument);
}

TEST(CemMethod, AResumedRunEqualsTheUninterruptedOneAndThreadsChangeNothing) {
  const LearnerConfig c = smallCem();
  const std::uint64_t budget = 3000;  // 7 rounds
  env::ToyCrawlerEnv e1;
  auto whole = makeLearner(c, kToy, 11, budget);
  whole->run(e1, budget);
  ASSERT_EQ(whole->iterations(), 7u);

  auto toyFactory = [] { return std::make_unique<env::ToyCrawlerEnv>(); };
  env::ToyCrawlerEnv e2;
  EnvPool two(e2, toyFactory, 2);
  auto first = makeLearner(c, kToy, 11, budget);
  EXPECT_FALSE(first->run(two, budget, {}, 3));  // 3 rounds on 2 threads, then "killed"
  const std::string path = testing::tempPath("cem_resume.ckpt");
  first->save(path);
  first.reset();
  auto resumed = Learner::load(path);
  EXPECT_EQ(resumed->algorithmAs<Cem>().budget(), budget) << "the schedule's budget is restored";
  env::ToyCrawlerEnv e3;
  EXPECT_TRUE(resumed->run(e3, budget));  // the rest on 1 thread
  ASSERT_EQ(whole->records().size(), resumed->records().size());
  for (std::size_t i = 0; i < whole->records().size(); ++i)
    EXPECT_TRUE(whole->records()[i] == resumed->records()[i]) << "record " << i;
  EXPECT_EQ(whole->serialize(), resumed->serialize());

  env::ToyCrawlerEnv e4;
  EnvPool pool(e4, toyFactory, 2);
  auto parallel = makeLearner(c, kToy, 11, budget);
  parallel->run(pool, budget);
  EXPECT_EQ(whole->serialize(), parallel->serialize()) << "2 threads";
  EXPECT_EQ(whole->bestParameters(), parallel->bestParameters());
}

// The extra spread decays over the budget the learner was made with: another planned budget
// draws other candidates from the second round on (the first round's progress is 0 for both).
TEST(CemMethod, TheExtraSpreadDecaysOverThePlannedBudget) {
  const LearnerConfig c = smallCem();
  auto candidates = [&](std::uint64_t planned) {
    env::ToyCrawlerEnv e;
    auto l = makeLearner(c, kToy, 4, planned);
    std::vector<Eigen::VectorXd> rounds;
    for (int k = 0; k < 2; ++k) {
      l->run(e, 800, {}, 1);
      rounds.push_back(l->algorithmAs<Cem>().state().candidates().front());
    }
    return rounds;
  };
  const auto a = candidates(800), b = candidates(1u << 20), never = candidates(0);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_NE(a[1], b[1]);
  // with budget 0 (not said) the extra spread never decays: the same as a very long budget's
  // second round up to the decay of 400 / 2^20
  EXPECT_EQ(never[0], b[0]);
  EXPECT_LT((never[1] - b[1]).cwiseAbs().maxCoeff(), 1e-3);
}

// On the toy crawler (best cycle 0.5 per step, a random policy ~0) CEM with search's defaults
// learns: 60,000 steps, the learner's last evaluation (50 episodes of the final mean), the median
// of seeds 0-4 above 0.2 (measured 0.097, 0.329, 0.340, 0.328, 0.115: median 0.328; the old
// search loop's test with these settings measured a median of 0.315).
TEST(CemMethod, LearnsTheToyCrawler) {
  LearnerConfig c("cem");
  c.eval.every = 60000;
  c.eval.episodes = 50;
  std::vector<double> last;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    env::ToyCrawlerEnv e;
    auto l = makeLearner(c, kToy, seed, 60000);
    l->run(e, 60000);
    last.push_back(l->records().back().eval_mean);
    std::printf("  cem on the toy crawler, seed %llu: %.3f per step\n",
                static_cast<unsigned long long>(seed), last.back());
  }
  std::sort(last.begin(), last.end());
  std::printf("  median %.3f (random ~0, best cycle 0.5)\n", last[2]);
  EXPECT_GT(last[2], 0.2);
}

}  // namespace
}  // namespace crawler::learn
