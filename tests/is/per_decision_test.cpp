// PerDecisionMixture against the estimator built directly from its definition, and against a
// known true value: on a task with M = 80 steps the per-decision estimate has a smaller error
// than the whole-episode Shelton estimate over the same pools.
#include "crawler/is/per_decision.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/policy/truncated_normal.hpp"
#include "test_rollout.hpp"

namespace crawler::is {
namespace {

using policy::SigmoidGaussianPolicy;
using core::Rng;
using testing::rollout;

Eigen::VectorXd randomTheta(const policy::PolicyShape& s, Rng& rng, double scale) {
  Eigen::VectorXd t(s.parameterCount());
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = scale * core::standardNormal(rng);
  return t;
}

LikelihoodCache makePool(env::Env& e, const policy::PolicyShape& shape, int n, int m,
                         double scale, Rng& rng) {
  std::vector<Eigen::VectorXd> thetas;
  std::vector<core::Episode> eps;
  for (int j = 0; j < n; ++j) {
    thetas.push_back(randomTheta(shape, rng, scale));
    eps.push_back(rollout(e, SigmoidGaussianPolicy(shape, thetas.back()), m, rng));
  }
  LikelihoodCache c(shape);
  c.reset(thetas, eps);
  return c;
}

// The definition, term by term: mixture prefix ratios of every episode, then the per-step
// weighted estimate.
Estimate direct(const LikelihoodCache& c, const Eigen::VectorXd& theta) {
  const SigmoidGaussianPolicy target(c.shape(), theta);
  std::vector<Eigen::VectorXd> prefix, rewards;
  for (int i = 0; i < c.size(); ++i) {
    std::vector<Eigen::VectorXd> behaviour;
    for (int j = 0; j < c.size(); ++j) behaviour.push_back(c.policy(j).stepLogProbs(c.episode(i)));
    prefix.push_back(mixturePrefixLogRatios(target.stepLogProbs(c.episode(i)), behaviour));
    rewards.push_back(c.episode(i).rewards);
  }
  return perDecisionWeighted(prefix, rewards);
}

TEST(PerDecisionMixture, MatchesTheDefinitionAfterReplacements) {
  env::ToyCrawlerEnv e;
  const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size()};
  Rng rng(31);
  LikelihoodCache c = makePool(e, shape, 10, 25, 1.0, rng);
  for (int k = 0; k < 30; ++k) {
    const Eigen::VectorXd t = randomTheta(shape, rng, 1.5);
    c.replace(k % c.size(), t, rollout(e, SigmoidGaussianPolicy(shape, t), 25, rng));
  }
  const PerDecisionMixture pd(c);
  for (int j = 0; j < c.size(); ++j) {
    const Estimate want = direct(c, c.theta(j));
    EXPECT_NEAR(pd.member(j).value, want.value, 1e-12);
    EXPECT_NEAR(pd.member(j).ess, want.ess, 1e-9);
    EXPECT_NEAR(pd.estimate(c.theta(j)).value, want.value, 1e-12);
  }
  const Eigen::VectorXd fresh = randomTheta(shape, rng, 1.0);
  EXPECT_NEAR(pd.estimate(fresh).value, direct(c, fresh).value, 1e-12);
  // the last prefix denominator of each episode is the cache's Shelton denominator
  for (int i = 0; i < c.size(); ++i)
    EXPECT_NEAR(pd.logPrefixMixture(i)(24), c.logMixture(i), 1e-9 * std::abs(c.logMixture(i)));
}

TEST(PerDecisionMixture, EqualPoliciesGiveThePlainMean) {
  env::ToyCrawlerEnv e;
  const policy::PolicyShape shape{e.spaces().observation.size(), e.spaces().action.size()};
  Rng rng(32);
  const Eigen::VectorXd theta = randomTheta(shape, rng, 1.0);
  std::vector<Eigen::VectorXd> thetas(6, theta);
  std::vector<core::Episode> eps;
  double sum = 0.0;
  for (int j = 0; j < 6; ++j) {
    eps.push_back(rollout(e, SigmoidGaussianPolicy(shape, theta), 15, rng));
    sum += eps.back().meanReward();
  }
  LikelihoodCache c(shape);
  c.reset(thetas, eps);
  const Estimate est = PerDecisionMixture(c).member(0);
  EXPECT_NEAR(est.value, sum / 6.0, 1e-12);
  EXPECT_NEAR(est.ess, 6.0, 1e-9);
}

// Known truth: TargetEnv's expected reward per step of a policy is analytic. Pools of N = 30
// episodes of M = 80 steps from random policies; the target is one more random policy. Over
// 300 pools (seed fixed) the per-decision estimate's root-mean-square error is below the
// whole-episode estimate's, and its mean ESS is larger.
TEST(PerDecisionMixture, LongEpisodesHaveSmallerErrorThanWholeEpisodeWeights) {
  env::TargetEnv e(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 0.8));
  const policy::PolicyShape shape{1, 1};
  Rng rng(33);
  const int pools = 300, n = 30, m = 80;
  double se_pd = 0.0, se_sh = 0.0, ess_pd = 0.0, ess_sh = 0.0;
  for (int k = 0; k < pools; ++k) {
    const LikelihoodCache c = makePool(e, shape, n, m, 1.0, rng);
    const SigmoidGaussianPolicy target(shape, randomTheta(shape, rng, 1.0));
    const Eigen::VectorXd mu = target.mean(e.x0());
    const policy::TruncMoments tm = policy::truncMoments(mu(0), target.stddev()(0));
    const double truth = e.expectedReward(Eigen::VectorXd::Constant(1, tm.mean),
                                          Eigen::VectorXd::Constant(1, tm.variance));
    const Estimate pd = PerDecisionMixture(c).estimate(target.parameters());
    const Estimate sh = c.shelton(target.parameters());
    se_pd += (pd.value - truth) * (pd.value - truth);
    se_sh += (sh.value - truth) * (sh.value - truth);
    ess_pd += pd.ess;
    ess_sh += sh.ess;
  }
  const double rmse_pd = std::sqrt(se_pd / pools), rmse_sh = std::sqrt(se_sh / pools);
  RecordProperty("rmse_per_decision", std::to_string(rmse_pd));
  RecordProperty("rmse_shelton", std::to_string(rmse_sh));
  std::printf("M=%d N=%d: rmse per-decision %.4f (mean ESS %.1f), whole-episode %.4f (%.1f)\n", m,
              n, rmse_pd, ess_pd / pools, rmse_sh, ess_sh / pools);
  EXPECT_LT(rmse_pd, rmse_sh);
  EXPECT_GT(ess_pd, ess_sh);
}

}  // namespace
}  // namespace crawler::is
