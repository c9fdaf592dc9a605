// policy/periodic_gaussian: the gait-shaped class's mathematics, tested as the sigmoid-Gaussian's
// is: its parameter count and layout, the mean it defines, sample moments against the truncated
// normal's exact ones (fixed seed, stated tolerance), the density integrating to 1, the gradient
// against finite differences, and the batch likelihood every estimator uses against its steps.
#include "crawler/policy/periodic_gaussian.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/core/episode.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::policy {
namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

PolicyShape shapeOf(int s, int j, const PolicyClass* c = &periodicGaussianClass()) {
  return PolicyShape{s, j, c};
}
// Both classes of the form: the moments, the density and the gradient are tested in each.
const std::vector<const PolicyClass*> kBoth = {&periodicGaussianClass(),
                                               &periodicGaussianFineClass()};

Eigen::VectorXd randomTheta(const PolicyShape& shape, std::uint64_t seed, double scale = 1.0) {
  core::Rng rng(seed);
  Eigen::VectorXd th(shape.parameterCount());
  for (Eigen::Index k = 0; k < th.size(); ++k) th(k) = scale * core::standardNormal(rng);
  return th;
}

TEST(PeriodicGaussianPolicy, ParametersGrowLinearlyInTheJointsWhateverTheSensors) {
  EXPECT_EQ(shapeOf(3, 2).parameterCount(), 15);     // crawler: (6 + 1) 2 + 1 (paper's: 14)
  EXPECT_EQ(shapeOf(16, 16).parameterCount(), 97);   // a 16-joint quadruped (paper's: 528)
  EXPECT_EQ(shapeOf(33, 25).parameterCount(), 351);  // nao: J 25, T 8 (paper's: 1,675)
  EXPECT_EQ(&findPolicyClass("periodic-gaussian"), &periodicGaussianClass());
  EXPECT_THROW(PeriodicGaussianPolicy(shapeOf(1, 2), Eigen::VectorXd::Zero(13)),
               std::invalid_argument);  // S < J
  EXPECT_THROW(PeriodicGaussianPolicy(shapeOf(3, 2), Eigen::VectorXd::Zero(14)),
               std::invalid_argument);
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(15);
  bad(3) = std::nan("");
  EXPECT_THROW(PeriodicGaussianPolicy(shapeOf(3, 2), bad), std::invalid_argument);
}

TEST(PeriodicGaussianPolicy, TheMeanIsTheTwoHarmonicCycleWithTouchFeedback) {
  // J = 2, T = 1: blocks (b, a1, c1, a2, c2, s, f) per joint, then theta_w = 0: w = pi/2
  Eigen::VectorXd th = Eigen::VectorXd::Zero(15);
  th.segment(0, 7) << 0.3, 1.0, -2.0, 0.5, 0.7, 0.0, 1.5;
  th.segment(7, 7) << -0.4, 0.0, 0.0, 0.0, -3.0, 2.0, 0.0;
  const PeriodicGaussianPolicy p(shapeOf(3, 2), th);
  EXPECT_DOUBLE_EQ(p.frequency(), kPi / 2);
  for (int t = 0; t < 6; ++t)
    for (double touch : {0.0, 1.0}) {
      const Eigen::Vector3d x(0.2, 0.9, touch);
      const double w = kPi / 2 * t;
      const double u0 = 0.3 + std::sin(w) - 2.0 * std::cos(w) + 0.5 * std::sin(2 * w) +
                        0.7 * std::cos(2 * w) + 1.5 * touch;
      const double u1 = -0.4 - 3.0 * std::cos(2 * w);
      const Eigen::VectorXd mu = p.meanAt(x, t);
      EXPECT_NEAR(mu(0), sigmoid(u0), 1e-15) << t;
      EXPECT_NEAR(mu(1), sigmoid(u1), 1e-15) << t;
    }
  // the joint angles are not inputs: only t and the touch bits move the mean
  EXPECT_EQ(p.meanAt(Eigen::Vector3d(0.0, 0.0, 1.0), 3),
            p.meanAt(Eigen::Vector3d(1.0, 1.0, 1.0), 3));
  EXPECT_NEAR(p.stddev()(0), 0.5 + 0.1, 1e-15);
  EXPECT_NEAR(p.stddev()(1), sigmoid(2.0) + 0.1, 1e-15);
  // the fine class: the same mean, the noise in (0.03, 0.08) instead of (0.1, 1.1)
  const PeriodicGaussianPolicy fine(shapeOf(3, 2, &periodicGaussianFineClass()), th);
  EXPECT_EQ(fine.meanAt(Eigen::Vector3d(0.2, 0.9, 1.0), 3),
            p.meanAt(Eigen::Vector3d(0.2, 0.9, 1.0), 3));
  EXPECT_NEAR(fine.stddev()(0), 0.03 + 0.05 * 0.5, 1e-15);
  EXPECT_NEAR(fine.stddev()(1), 0.03 + 0.05 * sigmoid(2.0), 1e-15);
  EXPECT_EQ(&findPolicyClass("periodic-gaussian-fine"), &periodicGaussianFineClass());
  EXPECT_TRUE(isPeriodicGaussian(periodicGaussianFineClass()));
  EXPECT_FALSE(isPeriodicGaussian(sigmoidGaussianClass()));
  // without t the action is undefined
  core::Rng rng(1);
  EXPECT_THROW(p.sample(Eigen::Vector3d::Zero(), rng), std::logic_error);
  EXPECT_THROW(p.logProb(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()), std::logic_error);
}

TEST(PeriodicGaussianPolicy, SampleMomentsAreTheTruncatedNormals) {
  for (const PolicyClass* c : kBoth) {
    SCOPED_TRACE(c->name());
    const PolicyShape shape = shapeOf(3, 2, c);
    Eigen::VectorXd th = randomTheta(shape, 4);
    if (c == &periodicGaussianFineClass()) th(5) = th(12) = -6.0;  // sigma near the floor
    const PeriodicGaussianPolicy p(shape, th);
    const Eigen::Vector3d x(0.5, 0.5, 1.0);
    const int t = 3, n = 40000;
    const Eigen::VectorXd mu = p.meanAt(x, t);
    core::Rng rng(11);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sq = Eigen::Vector2d::Zero();
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd a = p.sampleAt(x, t, rng);
      ASSERT_TRUE(a.minCoeff() >= 0.0 && a.maxCoeff() <= 1.0);
      sum += a;
      sq += a.cwiseAbs2();
    }
    for (int i = 0; i < 2; ++i) {
      const TruncMoments m = truncMoments(mu(i), p.stddev()(i));
      const double mean = sum(i) / n, var = sq(i) / n - mean * mean;
      // 5 standard errors of the mean; the variance to 3 % (its SE is ~1 % at this n)
      EXPECT_NEAR(mean, m.mean, 5 * std::sqrt(m.variance / n)) << i;
      EXPECT_NEAR(var, m.variance, 0.03 * m.variance) << i;
    }
  }
}

TEST(PeriodicGaussianPolicy, TheDensityIntegratesToOne) {
  for (const PolicyClass* c : kBoth) {
    const PolicyShape shape = shapeOf(1, 1, c);  // J = 1, T = 0
    for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
      Eigen::VectorXd th = randomTheta(shape, seed, 2.0);
      if (seed == 4) th(5) = -8.0;  // sigma at the floor
      const PeriodicGaussianPolicy p(shape, th);
      for (int t : {0, 1, 5}) {
        // Simpson's rule on 2,000 intervals of [0, 1]
        const int n = 2000;
        double integral = 0.0;
        for (int k = 0; k <= n; ++k) {
          const double a = double(k) / n;
          const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
          integral += w * std::exp(p.logProbAt(Eigen::VectorXd::Zero(1), t,
                                               Eigen::VectorXd::Constant(1, a)));
        }
        EXPECT_NEAR(integral / (3.0 * n), 1.0, 1e-8) << c->name() << " " << seed << " " << t;
      }
    }
  }
}

TEST(PeriodicGaussianPolicy, GradientMatchesFiniteDifferences) {
  for (const PolicyClass* c : kBoth) {
    SCOPED_TRACE(c->name());
    const PolicyShape shape = shapeOf(4, 2, c);  // T = 2
    const Eigen::VectorXd th = randomTheta(shape, 7);
    const PeriodicGaussianPolicy p(shape, th);
    core::Rng rng(3);
    for (int t : {0, 1, 2, 7}) {
      const Eigen::Vector4d x(0.3, 0.6, 1.0, 0.0);
      const Eigen::VectorXd a = p.sampleAt(x, t, rng);
      const Eigen::VectorXd g = p.gradLogProbAt(x, t, a);
      ASSERT_EQ(g.size(), th.size());
      for (Eigen::Index k = 0; k < th.size(); ++k) {
        const double h = 1e-6;
        Eigen::VectorXd up = th, down = th;
        up(k) += h;
        down(k) -= h;
        const double fd = (PeriodicGaussianPolicy(shape, up).logProbAt(x, t, a) -
                           PeriodicGaussianPolicy(shape, down).logProbAt(x, t, a)) /
                          (2 * h);
        EXPECT_NEAR(g(k), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "t " << t << " theta " << k;
      }
    }
  }
}

TEST(PeriodicGaussianPolicy, AnEpisodesLikelihoodIsItsStepsWithTheColumnAsTheTime) {
  const PolicyShape shape = shapeOf(3, 2);
  const PeriodicGaussianPolicy p(shape, randomTheta(shape, 9));
  core::Rng rng(5);
  core::Episode e;
  const int m = 20;
  e.observations.resize(3, m);
  e.actions.resize(2, m);
  e.rewards = Eigen::VectorXd::Zero(m);
  double sum = 0.0;
  for (int t = 0; t < m; ++t) {
    const Eigen::Vector3d x(0.5, 0.1, t % 3 == 0 ? 1.0 : 0.0);
    e.observations.col(t) = x;
    e.actions.col(t) = p.sampleAt(x, t, rng);
    sum += p.logProbAt(x, t, e.actions.col(t));
  }
  const Eigen::VectorXd steps = p.stepLogProbs(e);
  for (int t = 0; t < m; ++t)
    EXPECT_DOUBLE_EQ(steps(t), p.logProbAt(e.observations.col(t), t, e.actions.col(t)));
  EXPECT_NEAR(p.logProbEpisode(e), sum, 1e-12 * std::abs(sum));
  // the same actions at other times are another likelihood: time is part of the policy
  core::Episode shifted = e;
  shifted.observations.leftCols(m - 1) = e.observations.rightCols(m - 1);
  shifted.actions.leftCols(m - 1) = e.actions.rightCols(m - 1);
  EXPECT_NE(p.logProbEpisode(shifted), p.logProbEpisode(e));
}

}  // namespace
}  // namespace crawler::policy
