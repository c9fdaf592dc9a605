#include "crawler/is/likelihood_cache.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "test_rollout.hpp"

namespace crawler::is {
namespace {

using policy::SigmoidGaussianPolicy;
using core::Rng;

const policy::PolicyShape kShape{2, 2};

Eigen::VectorXd randomTheta(Rng& rng, double scale) {
  Eigen::VectorXd t(kShape.parameterCount());
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = scale * core::standardNormal(rng);
  return t;
}

core::Episode rollout(env::Env& e, const Eigen::VectorXd& theta, int m, Rng& rng) {
  return testing::rollout(e, SigmoidGaussianPolicy(kShape, theta), m, rng);
}

// n policies, theta ~ N(0, scale^2) each, and one episode of m steps of each.
std::pair<std::vector<Eigen::VectorXd>, std::vector<core::Episode>> experience(env::Env& e,
                                                                              Rng& rng, int n,
                                                                              int m, double scale) {
  std::vector<Eigen::VectorXd> thetas;
  std::vector<core::Episode> eps;
  for (int j = 0; j < n; ++j) {
    thetas.push_back(randomTheta(rng, scale));
    eps.push_back(rollout(e, thetas.back(), m, rng));
  }
  return {thetas, eps};
}

void expectMatchesRecomputation(const LikelihoodCache& c) {
  const Eigen::MatrixXd full = c.recomputeMatrix();
  ASSERT_EQ(full.rows(), c.size());
  for (int i = 0; i < c.size(); ++i)
    for (int j = 0; j < c.size(); ++j)
      ASSERT_EQ(c.logLikelihoods()(i, j), full(i, j)) << i << "," << j;  // same arithmetic
  const Eigen::VectorXd mix = c.recomputeLogMixtures();
  for (int i = 0; i < c.size(); ++i)
    ASSERT_NEAR(c.logMixture(i), mix(i), 1e-12 * std::max(1.0, std::abs(mix(i)))) << "row " << i;
}

TEST(LikelihoodCache, TheBatchKernelGivesEveryEntryOneWayAndStaysNearTheReference) {
  // The archive's kernel: rows (a new episode under every policy) and columns (every episode
  // under a new policy) are computed by different batch layouts, and must still agree bit for bit
  // with the matrix recomputed column by column; against the reference kernel, within float.
  env::ToyCrawlerEnv e;
  Rng rng(22);
  const int n = 20, m = 20;
  auto [thetas, eps] = experience(e, rng, n, m, 1.0);
  LikelihoodCache batch(kShape, 0, LikelihoodKernel::batch), reference(kShape);
  ASSERT_EQ(batch.kernel(), LikelihoodKernel::batch);
  batch.reset(thetas, eps);
  reference.reset(thetas, eps);
  for (int k = 0; k < 60; ++k) {
    const int slot = static_cast<int>(core::uniformIndex(rng, n));
    const Eigen::VectorXd t = randomTheta(rng, (k % 7 == 0) ? 8.0 : 1.0);
    const core::Episode h = rollout(e, t, m, rng);
    if (k % 3 == 0) {  // with the column handed in, as the archive does
      const Eigen::VectorXd col = batch.logLikelihoodsUnder(t);
      batch.replace(slot, t, h, col);
    } else {
      batch.replace(slot, t, h);
    }
    reference.replace(slot, t, h);
  }
  expectMatchesRecomputation(batch);
  const Eigen::MatrixXd diff = batch.logLikelihoods() - reference.logLikelihoods();
  EXPECT_LT(diff.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((batch.logMixtures() - reference.logMixtures()).cwiseAbs().maxCoeff(), 1e-4);
  // a class without a batch form falls back to the reference
  EXPECT_EQ(LikelihoodCache(policy::PolicyShape{2, 65}, 0, LikelihoodKernel::batch).kernel(),
            LikelihoodKernel::reference);
}

TEST(LikelihoodCache, UpdatesMatchFullRecomputationAfterManyReplacements) {
  env::ToyCrawlerEnv e;
  Rng rng(21);
  const int n = 12, m = 20;
  auto [thetas, eps] = experience(e, rng, n, m, 1.0);
  LikelihoodCache c(kShape);
  c.reset(thetas, eps);
  expectMatchesRecomputation(c);
  for (int k = 0; k < 500; ++k) {
    const int slot = static_cast<int>(core::uniformIndex(rng, n));
    // mixed scales: near-deterministic policies (sigma -> 0.1) make rows span hundreds of nats
    const double scale = (k % 7 == 0) ? 8.0 : 1.0;
    const Eigen::VectorXd t = randomTheta(rng, scale);
    c.replace(slot, t, rollout(e, t, m, rng));
    if (k % 50 == 0) expectMatchesRecomputation(c);
  }
  expectMatchesRecomputation(c);
  for (int i = 0; i < n; ++i) EXPECT_EQ(c.returns()(i), c.episode(i).meanReward());
}

TEST(LikelihoodCache, GrowsPastItsCapacityAndAKnownColumnGivesTheSameBits) {
  // an archive's use: append beyond the reserved room (the storage grows), then replace the
  // oldest slot in turn; a twin cache is given each new policy's column instead of computing it
  env::ToyCrawlerEnv e;
  Rng rng(23);
  const int m = 20;
  auto [thetas, eps] = experience(e, rng, 5, m, 1.0);
  LikelihoodCache c(kShape, 8), twin(kShape, 8);
  c.reset(thetas, eps);
  twin.reset(thetas, eps);
  for (int k = 0; k < 60; ++k) {
    const Eigen::VectorXd t = randomTheta(rng, k % 5 == 0 ? 6.0 : 1.0);
    core::Episode h = rollout(e, t, m, rng);
    const Eigen::VectorXd column = twin.logLikelihoodsUnder(t);
    if (c.size() < 20) {
      c.append(t, h);
      twin.append(t, h, column);
    } else {
      c.replace(k % 20, t, h);
      twin.replace(k % 20, t, h, column);
    }
    ASSERT_EQ(c.logLikelihoods(), twin.logLikelihoods()) << "step " << k;
    if (k % 10 == 0) expectMatchesRecomputation(c);
  }
  EXPECT_EQ(c.size(), 20);
  expectMatchesRecomputation(c);
  for (int i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c.returns()(i), c.episode(i).meanReward());
    EXPECT_EQ(c.logMixture(i), twin.logMixture(i));
  }
  EXPECT_THROW(twin.append(thetas[0], eps[0], Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(LikelihoodCache, RemovingDominantTermsStaysAccurate) {
  env::ToyCrawlerEnv e;
  Rng rng(22);
  const int n = 6, m = 20;
  auto [thetas, eps] = experience(e, rng, n, m, 0.5);
  LikelihoodCache c(kShape);
  c.reset(thetas, eps);
  // slot 0's own policy dominates row 0; replacing slot 1 then slot 0 exercises removal of
  // dominant terms
  for (int k = 0; k < 40; ++k) {
    const int slot = k % 2;
    const Eigen::VectorXd t = randomTheta(rng, 6.0);
    c.replace(slot, t, rollout(e, t, m, rng));
    expectMatchesRecomputation(c);
  }
  // beyond the n + 40 mandatory re-sums, some rows were re-summed by the precision guards
  EXPECT_GT(c.rowResums(), std::uint64_t(n + 40));
}

TEST(LikelihoodCache, SheltonOfAMemberEqualsItsColumn) {
  env::ToyCrawlerEnv e;
  Rng rng(23);
  const int n = 8, m = 10;
  auto [thetas, eps] = experience(e, rng, n, m, 1.0);
  LikelihoodCache c(kShape);
  c.reset(thetas, eps);
  for (int j = 0; j < n; ++j) {
    const Estimate a = c.sheltonMember(j), b = c.shelton(c.theta(j));
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.ess, b.ess);
    EXPECT_GE(a.ess, 1.0);
    EXPECT_LE(a.ess, n + 1e-9);
  }
}

TEST(LikelihoodCache, StateRestoreContinuesIdentically) {
  env::ToyCrawlerEnv e;
  Rng rng(24);
  const int n = 5, m = 10;
  auto [thetas, eps] = experience(e, rng, n, m, 1.0);
  LikelihoodCache a(kShape);
  a.reset(thetas, eps);
  for (int k = 0; k < 7; ++k) {
    const Eigen::VectorXd t = randomTheta(rng, 2.0);
    a.replace(k % n, t, rollout(e, t, m, rng));
  }
  LikelihoodCache b(kShape);
  b.restore(a.state());
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd t = randomTheta(rng, 2.0);
    const core::Episode ep = rollout(e, t, m, rng);
    a.replace(k % n, t, ep);
    b.replace(k % n, t, ep);
    for (int i = 0; i < n; ++i) ASSERT_EQ(a.logMixture(i), b.logMixture(i));
  }
  LikelihoodCache::State bad = a.state();
  bad.row_sum.resize(2);
  EXPECT_THROW(b.restore(bad), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::is
