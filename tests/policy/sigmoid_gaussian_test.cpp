#include "crawler/policy/sigmoid_gaussian.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "crawler/policy/truncated_normal.hpp"

namespace crawler::policy {
namespace {

Eigen::VectorXd randomTheta(int p, core::Rng& rng, double scale = 1.0) {
  Eigen::VectorXd t(p);
  for (int k = 0; k < p; ++k) t(k) = scale * core::standardNormal(rng);
  return t;
}

TEST(SigmoidGaussianPolicy, CrawlerHasFourteenParameters) {
  const PolicyShape shape{3, 2};
  EXPECT_EQ(shape.parameterCount(), 14);
  EXPECT_EQ(shape.policy_class, &sigmoidGaussianClass());
  EXPECT_EQ(&findPolicyClass("sigmoid-gaussian"), &sigmoidGaussianClass());
  EXPECT_THROW(findPolicyClass("gaussian"), std::invalid_argument);
  EXPECT_THROW(SigmoidGaussianPolicy(shape, Eigen::VectorXd::Zero(13)), std::invalid_argument);
}

TEST(SigmoidGaussianPolicy, SigmaParametersSitApartFromTheMeanWeights) {
  const PolicyShape shape{3, 2};
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(14);
  theta(SigmoidGaussianPolicy::sigmaIndex(3, 1)) = 2.0;          // s_1
  theta(SigmoidGaussianPolicy::meanWeightIndex(3, 5, 0)) = 1.5;  // w(5, 0): feature 1 - x_3
  const SigmoidGaussianPolicy p(shape, theta);
  EXPECT_DOUBLE_EQ(p.stddev()(0), 0.5 + 0.1);
  EXPECT_DOUBLE_EQ(p.stddev()(1), sigmoid(2.0) + 0.1);
  const Eigen::Vector3d x(0.2, 0.4, 0.0);
  EXPECT_DOUBLE_EQ(p.mean(x)(0), sigmoid(1.5));  // 1 - x_3 = 1
  EXPECT_DOUBLE_EQ(p.mean(x)(1), 0.5);
}

TEST(SigmoidGaussianPolicy, TheInterfacesPerStepTermsAgreeWithTheBatchedOnes) {
  // Policy::stepLogProbs' generic per-step loop against the class's one-matrix-product version
  const PolicyShape shape{3, 2};
  core::Rng rng(4);
  const SigmoidGaussianPolicy p(shape, randomTheta(14, rng));
  core::Episode e;
  e.observations = Eigen::MatrixXd::Random(3, 6).cwiseAbs();
  e.actions.resize(2, 6);
  e.rewards = Eigen::VectorXd::Zero(6);
  for (int t = 0; t < 6; ++t) e.actions.col(t) = p.sample(e.observations.col(t), rng);
  const Eigen::VectorXd batched = p.stepLogProbs(e);
  for (int t = 0; t < 6; ++t)
    EXPECT_NEAR(batched(t), p.logProb(e.observations.col(t), e.actions.col(t)), 1e-12);
  EXPECT_NEAR(p.logProbEpisode(e), batched.sum(), 1e-12);
  const std::unique_ptr<Policy> q = shape.make(p.parameters());
  EXPECT_EQ(q->parameters(), p.parameters());
  EXPECT_EQ(q->stepLogProbs(e), batched);
}

TEST(SigmoidGaussianPolicy, MeanAndSigmaFollowThePaper) {
  const PolicyShape shape{3, 2};
  Eigen::VectorXd theta(14);
  theta << 1, -2, 0.5, 0.3, 0.1, -0.7, 0.4,  // action 0: 6 mean weights, sigma weight
      -1, 0.2, 0.9, 1.1, -0.3, 0.6, -2.0;    // action 1
  const SigmoidGaussianPolicy p(shape, theta);
  Eigen::VectorXd x(3);
  x << 0.2, 0.7, 1.0;
  const Eigen::VectorXd f = p.features(x);
  ASSERT_EQ(f.size(), 7);
  EXPECT_DOUBLE_EQ(f(3), 0.8);
  EXPECT_DOUBLE_EQ(f(6), 1.0);
  const Eigen::VectorXd mu = p.mean(x);
  for (int i = 0; i < 2; ++i) {
    const double u = theta.segment(7 * i, 6).dot(f.head(6));
    EXPECT_NEAR(mu(i), 1.0 / (1.0 + std::exp(-u)), 1e-15);
    EXPECT_NEAR(p.stddev()(i), 1.0 / (1.0 + std::exp(-theta(7 * i + 6))) + 0.1, 1e-15);
  }
}

TEST(SigmoidGaussianPolicy, GradientMatchesFiniteDifferences) {
  core::Rng rng(5);
  const PolicyShape shape{3, 2};
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd theta = randomTheta(shape.parameterCount(), rng, 1.5);
    const SigmoidGaussianPolicy p(shape, theta);
    Eigen::VectorXd x(3);
    x << core::uniform01(rng), core::uniform01(rng), trial % 2;
    const Eigen::VectorXd a = p.sample(x, rng);
    const Eigen::VectorXd g = p.gradLogProb(x, a);
    for (int k = 0; k < shape.parameterCount(); ++k) {
      Eigen::VectorXd tp = theta, tm = theta;
      tp(k) += h;
      tm(k) -= h;
      const double fd = (SigmoidGaussianPolicy(shape, tp).logProb(x, a) -
                         SigmoidGaussianPolicy(shape, tm).logProb(x, a)) /
                        (2 * h);
      EXPECT_NEAR(g(k), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << k;
    }
  }
}

TEST(SigmoidGaussianPolicy, EpisodeLogProbIsTheSumOfSteps) {
  core::Rng rng(6);
  const PolicyShape shape{2, 3};
  const SigmoidGaussianPolicy p(shape, randomTheta(shape.parameterCount(), rng));
  core::Episode e;
  const int m = 9;
  e.observations.resize(2, m);
  e.actions.resize(3, m);
  e.rewards.setZero(m);
  double total = 0.0;
  for (int t = 0; t < m; ++t) {
    Eigen::VectorXd x(2);
    x << core::uniform01(rng), core::uniform01(rng);
    const Eigen::VectorXd a = p.sample(x, rng);
    e.observations.col(t) = x;
    e.actions.col(t) = a;
    total += p.logProb(x, a);
  }
  EXPECT_NEAR(p.logProbEpisode(e), total, 1e-12 * std::abs(total));
  EXPECT_EQ(p.stepLogProbs(e).size(), m);
}

TEST(SigmoidGaussianPolicy, SamplesHaveTheTruncatedMean) {
  core::Rng rng(8);
  const PolicyShape shape{1, 2};
  Eigen::VectorXd theta(6);
  theta << 2.0, -1.0, -3.0, 0.5, 1.0, 0.0;  // mu_0 high, sigma_0 large; mu_1 mid, sigma_1 ~0.6
  const SigmoidGaussianPolicy p(shape, theta);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.6);
  const Eigen::VectorXd mu = p.mean(x);
  const int n = 40000;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
  for (int i = 0; i < n; ++i) sum += p.sample(x, rng);
  for (int i = 0; i < 2; ++i) {
    const TruncMoments m = truncMoments(mu(i), p.stddev()(i));
    // 5 standard errors
    EXPECT_NEAR(sum(i) / n, m.mean, 5.0 * std::sqrt(m.variance / n));
  }
}

TEST(SigmoidGaussianPolicy, SameSeedSameActions) {
  const PolicyShape shape{3, 2};
  core::Rng r0(99);
  const SigmoidGaussianPolicy p(shape, randomTheta(14, r0));
  core::Rng a(1), b(1);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 0.3);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(p.sample(x, a), p.sample(x, b));
}

}  // namespace
}  // namespace crawler::policy
