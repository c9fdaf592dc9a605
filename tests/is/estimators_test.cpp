#include "crawler/is/estimators.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::is {
namespace {

using policy::SigmoidGaussianPolicy;
using policy::PolicyShape;
using core::Rng;

const PolicyShape kShape{1, 1};

// theta for S = J = 1: mu = sigmoid(w0 x + w1 (1 - x)), sigma = sigmoid(w2) + 0.1.
Eigen::VectorXd theta(double w0, double w1, double w2) {
  Eigen::VectorXd t(3);
  t << w0, w1, w2;
  return t;
}

core::Episode rollout(env::TargetEnv& e, const SigmoidGaussianPolicy& p, int m, Rng& rng) {
  core::Episode ep;
  ep.observations.resize(1, m);
  ep.actions.resize(1, m);
  ep.rewards.resize(m);
  Eigen::VectorXd x = e.reset(0);
  for (int t = 0; t < m; ++t) {
    const Eigen::VectorXd a = p.sample(x, rng);
    ep.observations.col(t) = x;
    ep.actions.col(t) = a;
    const env::StepResult r = e.step(a);
    ep.rewards(t) = r.reward;
    x = r.observation;
  }
  return ep;
}

double trueValue(const env::TargetEnv& e, const SigmoidGaussianPolicy& p) {
  const Eigen::VectorXd mu = p.mean(e.x0());
  Eigen::VectorXd m(mu.size()), v(mu.size());
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    const policy::TruncMoments tm = policy::truncMoments(mu(i), p.stddev()(i));
    m(i) = tm.mean;
    v(i) = tm.variance;
  }
  return e.expectedReward(m, v);
}

env::TargetEnv makeEnv() {
  return env::TargetEnv(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Constant(1, 0.8));
}

TEST(Estimators, LogSumExpAndEss) {
  Eigen::VectorXd v(3);
  v << 1000.0, 1000.0, 1000.0;
  EXPECT_NEAR(logSumExp(v), 1000.0 + std::log(3.0), 1e-12);
  EXPECT_EQ(logSumExp(Eigen::VectorXd()), -std::numeric_limits<double>::infinity());
  EXPECT_NEAR(effectiveSampleSize(Eigen::VectorXd::Constant(25, -800.0)), 25.0, 1e-12);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(10, -50.0);
  w(3) = 0.0;
  EXPECT_NEAR(effectiveSampleSize(w), 1.0, 1e-12);
}

TEST(Estimators, LogSpaceAgreesWithDirectProductsForShortEpisodes) {
  env::TargetEnv e = makeEnv();
  Rng rng(1);
  const SigmoidGaussianPolicy b(kShape, theta(0.5, -0.2, 0.0)), t(kShape, theta(1.5, 0.3, -1.0));
  const int n = 50, m = 5;
  Eigen::VectorXd log_w(n), w(n), ret(n);
  for (int i = 0; i < n; ++i) {
    const core::Episode ep = rollout(e, b, m, rng);
    double prod = 1.0;
    for (int k = 0; k < m; ++k) {
      const Eigen::VectorXd x = ep.observations.col(k), a = ep.actions.col(k);
      prod *= std::exp(t.logProb(x, a)) / std::exp(b.logProb(x, a));
    }
    w(i) = prod;
    log_w(i) = t.logProbEpisode(ep) - b.logProbEpisode(ep);
    ret(i) = ep.meanReward();
  }
  const double ord = (ret.array() * w.array()).sum() / n;
  const double wis = (ret.array() * w.array()).sum() / w.sum();
  const double ess = w.sum() * w.sum() / w.squaredNorm();
  EXPECT_NEAR(ordinaryIs(log_w, ret).value, ord, 1e-12 * std::abs(ord));
  EXPECT_NEAR(weightedIs(log_w, ret).value, wis, 1e-12 * std::abs(wis));
  EXPECT_NEAR(weightedIs(log_w, ret).ess, ess, 1e-10 * ess);
  EXPECT_NEAR(ordinaryIs(log_w, ret).ess, ess, 1e-10 * ess);
}

TEST(Estimators, LogSpaceStaysFiniteWhereDirectProductsUnderflow) {
  env::TargetEnv e = makeEnv();
  Rng rng(2);
  // target far from behaviour: per-step ratios ~1e-3, 200 steps -> products ~1e-600
  const SigmoidGaussianPolicy b(kShape, theta(0.0, 0.0, -3.0)), t(kShape, theta(4.0, 4.0, -3.0));
  const int n = 40, m = 200;
  Eigen::VectorXd log_w(n), ret(n), scaled(n);
  double direct_sum = 0.0;
  // the weighted estimate is invariant to a constant factor c per step: direct products of
  // c * ratio stay in range and give a reference
  const double log_c = 7.0;
  std::vector<core::Episode> eps;
  for (int i = 0; i < n; ++i) eps.push_back(rollout(e, b, m, rng));
  for (int i = 0; i < n; ++i) {
    const core::Episode& ep = eps[std::size_t(i)];
    double prod = 1.0, prod_scaled = 1.0;
    for (int k = 0; k < m; ++k) {
      const Eigen::VectorXd x = ep.observations.col(k), a = ep.actions.col(k);
      const double r = std::exp(t.logProb(x, a)) / std::exp(b.logProb(x, a));
      prod *= r;
      prod_scaled *= r * std::exp(log_c);
    }
    direct_sum += prod;
    scaled(i) = prod_scaled;
    log_w(i) = t.logProbEpisode(ep) - b.logProbEpisode(ep);
    ret(i) = ep.meanReward();
  }
  ASSERT_EQ(direct_sum, 0.0) << "the test needs the direct products to underflow";
  const Estimate w = weightedIs(log_w, ret);
  ASSERT_TRUE(std::isfinite(w.value));
  ASSERT_TRUE(std::isfinite(w.ess));
  const double ref = (ret.array() * scaled.array()).sum() / scaled.sum();
  EXPECT_NEAR(w.value, ref, 1e-9 * std::abs(ref));
  EXPECT_GE(w.ess, 1.0);
  const Estimate o = ordinaryIs(log_w, ret);
  EXPECT_TRUE(std::isfinite(o.value));  // tiny but finite (may be 0 after exp of -600)
}

TEST(Estimators, OrdinaryIsIsUnbiased) {
  env::TargetEnv e = makeEnv();
  Rng rng(3);
  const SigmoidGaussianPolicy b(kShape, theta(0.2, 0.2, 0.5)), t(kShape, theta(1.2, 0.8, -0.5));
  const double truth = trueValue(e, t);
  const int reps = 3000, n = 10, m = 3;
  double s = 0.0, s2 = 0.0, spd = 0.0, spd2 = 0.0;
  for (int r = 0; r < reps; ++r) {
    Eigen::VectorXd log_w(n), ret(n);
    std::vector<Eigen::VectorXd> prefix, rewards;
    for (int i = 0; i < n; ++i) {
      const core::Episode ep = rollout(e, b, m, rng);
      log_w(i) = t.logProbEpisode(ep) - b.logProbEpisode(ep);
      ret(i) = ep.meanReward();
      prefix.push_back(prefixLogRatios(t.stepLogProbs(ep), b.stepLogProbs(ep)));
      rewards.push_back(ep.rewards);
    }
    const double v = ordinaryIs(log_w, ret).value;
    s += v;
    s2 += v * v;
    const double vp = perDecisionOrdinary(prefix, rewards).value;
    spd += vp;
    spd2 += vp * vp;
  }
  const double mean = s / reps, se = std::sqrt((s2 / reps - mean * mean) / reps);
  EXPECT_NEAR(mean, truth, 4.0 * se) << "truth " << truth << " se " << se;
  const double mean_pd = spd / reps, se_pd = std::sqrt((spd2 / reps - mean_pd * mean_pd) / reps);
  EXPECT_NEAR(mean_pd, truth, 4.0 * se_pd) << "truth " << truth << " se " << se_pd;
  EXPECT_LT(se_pd, se);  // per-decision weighting has lower variance here
}

TEST(Estimators, WeightedAndPerDecisionWeightedConverge) {
  env::TargetEnv e = makeEnv();
  Rng rng(4);
  const SigmoidGaussianPolicy b(kShape, theta(0.2, 0.2, 0.5)), t(kShape, theta(1.2, 0.8, -0.5));
  const double truth = trueValue(e, t);
  const int n = 20000, m = 3;
  Eigen::VectorXd log_w(n), ret(n);
  std::vector<Eigen::VectorXd> prefix, rewards;
  for (int i = 0; i < n; ++i) {
    const core::Episode ep = rollout(e, b, m, rng);
    log_w(i) = t.logProbEpisode(ep) - b.logProbEpisode(ep);
    ret(i) = ep.meanReward();
    prefix.push_back(prefixLogRatios(t.stepLogProbs(ep), b.stepLogProbs(ep)));
    rewards.push_back(ep.rewards);
  }
  const Estimate w = weightedIs(log_w, ret);
  EXPECT_NEAR(w.value, truth, 0.005);
  EXPECT_GT(w.ess, 100.0);
  EXPECT_LT(w.ess, n);
  const Estimate pd = perDecisionWeighted(prefix, rewards);
  EXPECT_NEAR(pd.value, truth, 0.005);
  EXPECT_GT(pd.ess, w.ess);  // early steps carry fewer ratios
}

TEST(Estimators, SheltonMultiPolicyConverges) {
  env::TargetEnv e = makeEnv();
  Rng rng(5);
  std::vector<SigmoidGaussianPolicy> behaviours = {
      SigmoidGaussianPolicy(kShape, theta(-0.5, 0.0, 0.0)), SigmoidGaussianPolicy(kShape, theta(0.5, 1.0, 0.5)),
      SigmoidGaussianPolicy(kShape, theta(2.0, 0.5, -1.0)), SigmoidGaussianPolicy(kShape, theta(0.0, -1.0, 1.0))};
  const SigmoidGaussianPolicy t(kShape, theta(1.0, 1.0, -0.5));
  const double truth = trueValue(e, t);
  const int per = 4000, m = 4;
  const int n = per * int(behaviours.size());
  Eigen::VectorXd log_t(n), log_mix(n), ret(n);
  std::vector<Eigen::VectorXd> prefix, rewards;
  int i = 0;
  for (const auto& b : behaviours) {
    for (int k = 0; k < per; ++k, ++i) {
      const core::Episode ep = rollout(e, b, m, rng);
      Eigen::VectorXd lb(Eigen::Index(behaviours.size()));
      std::vector<Eigen::VectorXd> steps;
      for (std::size_t j = 0; j < behaviours.size(); ++j) {
        lb(Eigen::Index(j)) = behaviours[j].logProbEpisode(ep);
        steps.push_back(behaviours[j].stepLogProbs(ep));
      }
      log_t(i) = t.logProbEpisode(ep);
      log_mix(i) = logSumExp(lb);
      ret(i) = ep.meanReward();
      prefix.push_back(mixturePrefixLogRatios(t.stepLogProbs(ep), steps));
      rewards.push_back(ep.rewards);
    }
  }
  const Estimate s = sheltonIs(log_t, log_mix, ret);
  EXPECT_NEAR(s.value, truth, 0.005) << "truth " << truth;
  EXPECT_GT(s.ess, 500.0);
  EXPECT_NEAR(perDecisionWeighted(prefix, rewards).value, truth, 0.005);
  // the last prefix ratio of the mixture is the episode's Shelton log weight
  EXPECT_NEAR(prefix.back()(m - 1), log_t(n - 1) - log_mix(n - 1), 1e-10);
}

TEST(Estimators, SheltonWithOneBehaviourIsWeightedIs) {
  Eigen::VectorXd lt(4), lb(4), r(4);
  lt << -1, -2, -3, -0.5;
  lb << -1.5, -1, -2, -2;
  r << 1, 2, 3, 4;
  const Estimate a = sheltonIs(lt, lb, r), b = weightedIs(lt - lb, r);
  EXPECT_DOUBLE_EQ(a.value, b.value);
  EXPECT_DOUBLE_EQ(a.ess, b.ess);
}


// The weights below e^-708 are 0 (estimators.cpp: Eigen's exp gives subnormals there, which are
// slow); every other weight, and so every value and ESS whose sums are not themselves ~1e-308,
// keeps the bits of the plain form exp(log_w - max).
TEST(Estimators, WeightsFarBelowTheLargestAreZeroAndTheValuesKeepTheirBits) {
  Rng rng(17);
  for (const int k : {1000, 999}) {  // 999: the vectorised exp's scalar tail too
    for (const double spread : {5.0, 700.0, 5000.0}) {
      Eigen::VectorXd lw(k), r(k);
      for (int i = 0; i < k; ++i) {
        lw(i) = -spread * core::uniform01(rng) + 40.0;
        r(i) = 3.0 * core::standardNormal(rng);
      }
      lw(7) = -std::numeric_limits<double>::infinity();
      const double m = lw.maxCoeff();
      const Eigen::ArrayXd w = (lw.array() - m).exp();  // the plain form
      const double sw = w.sum();
      const Estimate e = weightedIs(lw, r);
      EXPECT_EQ(e.value, (r.array() * w).sum() / sw) << k << " " << spread;
      EXPECT_EQ(e.ess, sw * sw / w.square().sum()) << k << " " << spread;
      EXPECT_EQ(effectiveSampleSize(lw), w.sum() * w.sum() / w.square().sum());
    }
  }
  // where the sum R w is made of the small weights alone, they are 0, not subnormal
  Eigen::VectorXd lw(3), r(3);
  lw << 0.0, -709.0, -5000.0;
  r << 0.0, 1.0, 1.0;
  EXPECT_GT(((lw.array()).exp() * r.array()).sum(), 0.0) << "Eigen's exp: subnormal, not 0";
  EXPECT_EQ(weightedIs(lw, r).value, 0.0);
  EXPECT_EQ(weightedIs(lw, r).ess, 1.0);
}

// The tempering's halvings answer from the weights near the largest where the answer is clear
// (estimators.cpp); alpha and the value must be the plain bisection's, bit for bit.
TEST(Estimators, TemperingGivesThePlainBisectionsBits) {
  const double inf = std::numeric_limits<double>::infinity();
  Rng rng(23);
  int tempered_cases = 0;
  for (const int k : {30, 1000}) {
    for (const double spread : {20.0, 300.0, 3000.0}) {
      for (const double target : {1.5, 3.0, 10.0}) {
        for (int rep = 0; rep < 4; ++rep) {
          Eigen::VectorXd lw(k), r(k);
          for (int i = 0; i < k; ++i) {
            // few near the top, most far below (as an archive's log weights are)
            const double u = core::uniform01(rng);
            lw(i) = -spread * std::sqrt(u) - 100.0;
            r(i) = 2.0 * core::standardNormal(rng);
          }
          lw(3) = -inf;
          const auto usable = lw.array() > -inf;
          const auto tempered = [&](double alpha) -> Eigen::VectorXd {
            return usable.select(alpha * lw.array(), -inf).matrix();
          };
          if (!(effectiveSampleSize(lw) < target)) continue;
          ++tempered_cases;
          double lo = 0.0, hi = 1.0;
          for (int h = 0; h < 50; ++h) {
            const double mid = 0.5 * (lo + hi);
            (effectiveSampleSize(tempered(mid)) >= target ? lo : hi) = mid;
          }
          double alpha = -1.0;
          const Estimate e = temperedWeightedIs(lw, r, target, &alpha);
          EXPECT_EQ(alpha, lo) << k << " " << spread << " " << target << " " << rep;
          const Estimate plain = weightedIs(tempered(lo), r);
          EXPECT_EQ(e.value, plain.value);
          EXPECT_EQ(e.ess, plain.ess);
        }
      }
    }
  }
  EXPECT_GE(tempered_cases, 50);
}

TEST(Estimators, TemperedWeightsReachTheTargetEssWithTheLargestExponent) {
  // log weights spread over 60 nats: the plain weights sit on one episode
  Eigen::VectorXd lw(6), r(6);
  lw << 0.0, -10.0, -20.0, -30.0, -45.0, -60.0;
  r << 5.0, 1.0, 2.0, 3.0, 4.0, 6.0;
  const Estimate plain = weightedIs(lw, r);
  EXPECT_LT(plain.ess, 1.0001);
  for (double target : {1.5, 2.0, 3.0, 5.0}) {
    double alpha = -1.0;
    const Estimate t = temperedWeightedIs(lw, r, target, &alpha);
    ASSERT_GT(alpha, 0.0);
    ASSERT_LT(alpha, 1.0);
    EXPECT_NEAR(t.ess, target, 1e-9) << "ESS is continuous in alpha: the bisection lands on it";
    EXPECT_LT(effectiveSampleSize((alpha * 1.000001) * lw), target) << "alpha is the largest";
    // the value is the weighted mean under w^alpha, computed directly
    const Eigen::ArrayXd w = (alpha * lw.array()).exp();
    EXPECT_NEAR(t.value, (w * r.array()).sum() / w.sum(), 1e-12);
  }
  // a target the plain weights already reach, or off: weightedIs bit for bit
  Eigen::VectorXd flat(3), rf(3);
  flat << -1.0, -1.1, -0.9;
  rf << 1.0, 2.0, 3.0;
  for (double target : {0.0, 2.0}) {
    const Estimate a = temperedWeightedIs(flat, rf, target), b = weightedIs(flat, rf);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.ess, b.ess);
  }
  // a target above the number of non-zero weights: alpha -> 0, the plain mean of those
  Eigen::VectorXd some(4), rs(4);
  some << 0.0, -50.0, -std::numeric_limits<double>::infinity(), -80.0;
  rs << 1.0, 2.0, 100.0, 3.0;
  const Estimate all = temperedWeightedIs(some, rs, 10.0);
  EXPECT_NEAR(all.value, 2.0, 1e-6) << "the zero-weight episode stays out";
  EXPECT_NEAR(all.ess, 3.0, 1e-6);
  // through Shelton's estimator
  Eigen::VectorXd lt(3), lm(3);
  lt << -1.0, -30.0, -60.0;
  lm << -2.0, -2.0, -2.0;
  const Estimate s = sheltonIs(lt, lm, rf, 2.0);
  EXPECT_NEAR(s.ess, 2.0, 1e-9);
  EXPECT_EQ(sheltonIs(lt, lm, rf).value, weightedIs(lt - lm, rf).value);
}

}  // namespace
}  // namespace crawler::is
