// The batch likelihood kernel (is/batch_likelihood.hpp) against the double-precision reference
// (Policy::logProbEpisode), and against itself: the same bits whichever path, batch or lane.
#include "crawler/is/batch_likelihood.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <gtest/gtest.h>

#include "crawler/env/toy_env.hpp"
#include "crawler/policy/periodic_gaussian.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/policy/truncated_normal.hpp"
#include "test_rollout.hpp"

namespace crawler::is {
namespace {

using core::Rng;

Eigen::VectorXd randomTheta(const policy::PolicyShape& shape, Rng& rng, double scale) {
  Eigen::VectorXd t(shape.parameterCount());
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = scale * core::standardNormal(rng);
  return t;
}

// Episodes with random observations and actions in [0, 1] (lengths 1 .. m), of any shape.
core::Episode randomEpisode(int s, int j, int m, Rng& rng) {
  core::Episode h;
  h.observations.resize(s, m);
  h.actions.resize(j, m);
  h.rewards = Eigen::VectorXd::Zero(m);
  for (int t = 0; t < m; ++t) {
    for (int k = 0; k < s; ++k) h.observations(k, t) = core::uniform01(rng);
    for (int i = 0; i < j; ++i) h.actions(i, t) = core::uniform01(rng);
  }
  return h;
}

// An episode of the periodic class: J joint positions and T touch bits (0 or 1) observed, the
// actions drawn from `p` at each decision t, so they lie where the policy puts its mass.
core::Episode periodicEpisode(const policy::PeriodicGaussianPolicy& p, int m, Rng& rng) {
  const int s = p.shape().observation_size, j = p.shape().action_size;
  core::Episode h = randomEpisode(s, j, m, rng);
  for (int t = 0; t < m; ++t) {
    for (int k = j; k < s; ++k) h.observations(k, t) = core::uniform01(rng) < 0.4 ? 1.0 : 0.0;
    h.actions.col(t) = p.sampleAt(h.observations.col(t), t, rng);
  }
  return h;
}

policy::PolicyShape periodicShape(int s, int j,
                                  const policy::PolicyClass* c = &policy::periodicGaussianClass()) {
  return policy::PolicyShape{s, j, c};
}

struct PathGuard {
  ~PathGuard() { setKernelPath(KernelPath::automatic); }
};

TEST(BatchLikelihood, NormaliserTableIsWithinOneMillionthOfTheExactZ) {
  // Z(mu) = mass of N(mu, sigma^2) inside [0, 1], from the policy's piecewise polynomial, read
  // back by a one-episode batch: log Pr of action a = mu (z = 0) is -lsn - log Z(mu).
  const policy::PolicyShape shape{1, 1};
  for (const double s_param : {-30.0, -2.0, 0.0, 2.0, 30.0}) {  // sigma 0.1 ... 1.1
    for (int n = 0; n <= 200; ++n) {
      const double u = -6.0 + 12.0 * n / 200.0;  // mean argument
      // theta = (w_on, w_off, s): u = w_on x + w_off (1 - x) at x = 1 is w_on
      Eigen::VectorXd theta(3);
      theta << u, 0.0, s_param;
      const policy::SigmoidGaussianPolicy p(shape, theta);
      const BatchPolicy bp(p);
      core::Episode h;
      h.observations = Eigen::MatrixXd::Ones(1, 1);
      h.actions.resize(1, 1);
      h.rewards = Eigen::VectorXd::Zero(1);
      const double mu = p.mean(h.observations.col(0))(0);
      const double sigma = p.stddev()(0);
      h.actions(0, 0) = mu;
      const double got = batchLogLikelihood(bp, h);
      const double exact = -std::log(sigma) - policy::kLogSqrt2Pi -
                           policy::truncLogNormaliser(mu, sigma);
      // float rounding of mu, sigma and the table: 1e-6 nats (stated tolerance)
      EXPECT_NEAR(got, exact, 1e-6) << "u " << u << " sigma " << sigma;
    }
  }
}

TEST(BatchLikelihood, MatchesTheReferenceKernelOnRealAndRandomEpisodes) {
  env::ToyCrawlerEnv e;
  Rng rng(7);
  const policy::PolicyShape shape{2, 2};
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd theta = randomTheta(shape, rng, k % 5 == 0 ? 8.0 : 2.0);
    const policy::SigmoidGaussianPolicy p(shape, theta);
    const BatchPolicy bp(p);
    const core::Episode h = testing::rollout(e, p, 20, rng);
    const double ref = p.logProbEpisode(h), got = batchLogLikelihood(bp, h);
    // float arithmetic on 40 terms: within 5e-5 nats of the reference (the worst seen: 5e-6)
    EXPECT_NEAR(got, ref, 5e-5 * std::max(1.0, std::abs(ref) / 40.0)) << k;
    worst = std::max(worst, std::abs(got - ref));
  }
  RecordProperty("worst_abs_error", std::to_string(worst));
  // many joints and sensors, long episodes (the fold of the Z product every 72 factors)
  for (const auto& [s, j, m] : {std::tuple{13, 12, 200}, std::tuple{5, 64, 30}}) {
    const policy::PolicyShape big{s, j};
    const policy::SigmoidGaussianPolicy p(big, randomTheta(big, rng, 1.0));
    const core::Episode h = randomEpisode(s, j, m, rng);
    const double ref = p.logProbEpisode(h);
    EXPECT_NEAR(batchLogLikelihood(BatchPolicy(p), h), ref, 1e-6 * std::abs(ref))
        << s << "x" << j << ", " << m << " steps";
  }
}

// log Pr(episode i | policy j) by columns (one policy, the stored episodes) on every kernel path
// the CPU has, each checked to be the same bits as by rows (one episode, many policies), as
// alone for every 10th episode, and as on the first path; the matrix of the last path.
Eigen::MatrixXd sameBitsEverywhere(const std::vector<BatchPolicy>& batch,
                                   const std::vector<core::Episode>& episodes,
                                   const EpisodeColumnStore& store) {
  const int n = int(episodes.size()), m = int(batch.size());
  std::vector<const BatchPolicy*> all;
  for (const auto& b : batch) all.push_back(&b);
  Eigen::MatrixXd first, by_column(n, m), by_row(n, m);
  for (const KernelPath path : {KernelPath::generic, KernelPath::avx512}) {
    if (!kernelPathAvailable(path)) continue;
    setKernelPath(path);
    for (int j = 0; j < m; ++j)
      by_column.col(j) = batchLogLikelihoods(batch[std::size_t(j)], store);
    for (int i = 0; i < n; ++i)
      by_row.row(i) = batchLogLikelihoods(all, episodes[std::size_t(i)]).transpose();
    // rows from stores that keep the periodic class's phases: for 13 decisions, set before the
    // policies (each set() computes its block's), so the longer episodes' later phases are
    // computed in the row; and for 64, set after them (every block at once)
    const int s = batch[0].tables().observation_size, a = batch[0].tables().action_size;
    PolicyRowStore short_table(s, a), long_table(s, a);
    short_table.setPhaseSteps(13);
    for (int j = m; j-- > 0;) short_table.set(j, batch[std::size_t(j)]);
    for (int j = 0; j < m; ++j) long_table.set(j, batch[std::size_t(j)]);
    long_table.setPhaseSteps(64);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd s13 = batchLogLikelihoods(short_table, episodes[std::size_t(i)]);
      const Eigen::VectorXd s64 = batchLogLikelihoods(long_table, episodes[std::size_t(i)]);
      for (int j = 0; j < m; ++j) {
        EXPECT_EQ(s13(j), by_row(i, j)) << kernelPathName() << " phases 13: " << i << "," << j;
        EXPECT_EQ(s64(j), by_row(i, j)) << kernelPathName() << " phases 64: " << i << "," << j;
      }
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) {
        EXPECT_EQ(by_column(i, j), by_row(i, j)) << kernelPathName() << " " << i << "," << j;
        if (i % 10 == 0) {
          EXPECT_EQ(by_column(i, j),
                    batchLogLikelihood(batch[std::size_t(j)], episodes[std::size_t(i)]));
        }
      }
    if (first.size() == 0) first = by_column;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j)
        EXPECT_EQ(by_column(i, j), first(i, j)) << "path " << i << "," << j;
  }
  return by_column;
}

// n random policies of class P (parameters ~ N(0, 2^2)) and their kernel forms.
template <class P>
std::pair<std::vector<P>, std::vector<BatchPolicy>> randomPolicies(const policy::PolicyShape& shape,
                                                                   int n, Rng& rng) {
  std::pair<std::vector<P>, std::vector<BatchPolicy>> out;
  for (int j = 0; j < n; ++j) out.first.emplace_back(shape, randomTheta(shape, rng, 2.0));
  for (const auto& p : out.first) out.second.emplace_back(p);
  return out;
}

TEST(BatchLikelihood, SameBitsAlonePerEpisodePerPolicyAndOnEveryPath) {
  PathGuard guard;
  Rng rng(3);
  const auto [policies, batch] =
      randomPolicies<policy::SigmoidGaussianPolicy>(policy::PolicyShape{3, 2}, 37, rng);
  std::vector<core::Episode> episodes;
  EpisodeColumnStore store(3, 2);
  for (int i = 0; i < 41; ++i) {  // lengths 1 .. 25, not a multiple of the 16 lanes
    episodes.push_back(randomEpisode(3, 2, 1 + int(core::uniformIndex(rng, 25)), rng));
    if (i == 5) episodes.back().actions(1, 0) = 1.5;  // outside [0, 1]: -inf
    store.set(i, episodes.back());
  }
  int paths = 0;
  for (const KernelPath p : {KernelPath::generic, KernelPath::avx512})
    paths += kernelPathAvailable(p);
  RecordProperty("paths", std::to_string(paths));
  const Eigen::MatrixXd by_column = sameBitsEverywhere(batch, episodes, store);
  EXPECT_EQ(by_column(5, 0), -std::numeric_limits<double>::infinity());
  // a slot overwritten by a shorter episode keeps no trace of the longer one
  store.set(3, episodes[7]);
  EXPECT_EQ(batchLogLikelihoods(batch[0], store)(3), batchLogLikelihood(batch[0], episodes[7]));
}

TEST(BatchLikelihood, PeriodicClassMatchesItsReference) {
  // the periodic class's phase, harmonics and touch feedback in float against
  // PeriodicGaussianPolicy::logProbEpisode (double, std::sin): a 2-joint crawler with 1 touch
  // bit, the 8-joint quadruped's shape (4 feet), 12 joints without touch, and 200-step episodes
  // (w t up to 600 rad: the range reduction)
  Rng rng(11);
  double worst = 0.0;
  for (const auto& [s, j, m, scale] :
       {std::tuple{3, 2, 20, 2.0}, std::tuple{3, 2, 20, 8.0}, std::tuple{12, 8, 20, 2.0},
        std::tuple{12, 12, 20, 1.0}, std::tuple{12, 8, 200, 2.0}}) {
    const policy::PolicyShape shape = periodicShape(s, j);
    for (int k = 0; k < 40; ++k) {
      const policy::PeriodicGaussianPolicy p(shape, randomTheta(shape, rng, scale));
      const core::Episode h = periodicEpisode(p, m, rng);
      const double ref = p.logProbEpisode(h), got = batchLogLikelihood(BatchPolicy(p), h);
      // float arithmetic on J M terms: within 1e-6 nats per term plus float's rounding of the
      // sum, 2e-7 of it, of the reference (the worst seen: 1.2e-6 per term, on a 20-step
      // unlikely episode of -519 nats)
      const auto tol = [&](double v) { return 1e-6 * j * m + 2e-7 * std::abs(v); };
      EXPECT_NEAR(got, ref, tol(ref)) << s << "x" << j << ", " << m << " steps, policy " << k;
      worst = std::max(worst, std::abs(got - ref) / (j * m));
      // and a random episode, whose actions the policy finds unlikely
      const core::Episode r = randomEpisode(s, j, m, rng);
      const double ref_r = p.logProbEpisode(r), got_r = batchLogLikelihood(BatchPolicy(p), r);
      EXPECT_NEAR(got_r, ref_r, tol(ref_r)) << s << "x" << j << ", " << m << " steps, policy " << k;
      worst = std::max(worst, std::abs(got_r - ref_r) / (j * m));
    }
  }
  RecordProperty("worst_abs_error_per_term", std::to_string(worst));
  std::printf("worst error per term %.3g nats\n", worst);
}

// The fine class (noise floor 0.03): its normaliser Z(mu) changes over a few hundredths of mu
// near 0 and 1, where the 32 degree-5 pieces interpolate it within 3.4e-6 (against 2e-9 at the
// floor of 0.1; the Chebyshev error of Z computed apart), and its (a - mu)^2 / 2 sigma^2 terms
// reach 550 nats, so float's rounding is larger too. Policies with every sigma near the floor
// and policies as drawn, means saturated (scale 8) and not.
TEST(BatchLikelihood, PeriodicFineClassMatchesItsReference) {
  Rng rng(12);
  double worst = 0.0;
  for (const auto& [s, j, m, scale, narrow] :
       {std::tuple{3, 2, 20, 2.0, false}, std::tuple{3, 2, 20, 8.0, true},
        std::tuple{16, 12, 20, 2.0, true}, std::tuple{16, 12, 20, 8.0, false}}) {
    const policy::PolicyShape shape = periodicShape(s, j, &policy::periodicGaussianFineClass());
    for (int k = 0; k < 40; ++k) {
      Eigen::VectorXd th = randomTheta(shape, rng, scale);
      const int block = policy::PeriodicGaussianPolicy::kTermsPerJoint + (s - j);
      if (narrow)
        for (int i = 0; i < j; ++i) th(i * block + 5) = -4.0 - 4.0 * core::uniform01(rng);
      const policy::PeriodicGaussianPolicy p(shape, th);
      const core::Episode h = periodicEpisode(p, m, rng);
      const double ref = p.logProbEpisode(h), got = batchLogLikelihood(BatchPolicy(p), h);
      // within 1e-5 nats per term plus float's rounding of the sum, 2e-7 of it (the worst seen:
      // 2.3e-5 per term, inside the second part)
      const auto tol = [&](double v) { return 1e-5 * j * m + 2e-7 * std::abs(v); };
      EXPECT_NEAR(got, ref, tol(ref)) << s << "x" << j << ", policy " << k;
      worst = std::max(worst, std::abs(got - ref) / (j * m));
      const core::Episode r = randomEpisode(s, j, m, rng);
      const double ref_r = p.logProbEpisode(r), got_r = batchLogLikelihood(BatchPolicy(p), r);
      EXPECT_NEAR(got_r, ref_r, tol(ref_r)) << s << "x" << j << ", policy " << k;
      worst = std::max(worst, std::abs(got_r - ref_r) / (j * m));
    }
  }
  RecordProperty("worst_abs_error_per_term", std::to_string(worst));
  std::printf("worst error per term %.3g nats\n", worst);
}

TEST(BatchLikelihood, PeriodicClassSameBitsPerEpisodePerPolicyAndOnEveryPath) {
  PathGuard guard;
  Rng rng(5);
  const auto [policies, batch] =  // 4 joints, 2 touch bits
      randomPolicies<policy::PeriodicGaussianPolicy>(periodicShape(6, 4), 21, rng);
  std::vector<core::Episode> episodes;
  EpisodeColumnStore store(6, 4);
  for (int i = 0; i < 19; ++i) {  // lengths 1 .. 40
    episodes.push_back(
        periodicEpisode(policies[std::size_t(i)], 1 + int(core::uniformIndex(rng, 40)), rng));
    store.set(i, episodes.back());
  }
  const Eigen::MatrixXd by_column = sameBitsEverywhere(batch, episodes, store);
  EXPECT_TRUE(by_column.allFinite());
  // one store holds one class
  PolicyRowStore rows(6, 4);
  rows.set(0, batch[0]);
  const policy::PolicyShape paper{6, 4};
  const policy::SigmoidGaussianPolicy sg(paper, randomTheta(paper, rng, 1.0));
  EXPECT_THROW(rows.set(1, BatchPolicy(sg)), std::invalid_argument);
  rows.clear();
  EXPECT_NO_THROW(rows.set(0, BatchPolicy(sg)));
}

TEST(BatchLikelihood, RefusesWhatItCannotTake) {
  const policy::PolicyShape too_many{2, 65};
  EXPECT_FALSE(batchKernelSupports(too_many));
  EXPECT_TRUE(batchKernelSupports(policy::PolicyShape{2, 64}));
  EXPECT_TRUE(batchKernelSupports(periodicShape(2, 2)));
  EXPECT_FALSE(batchKernelSupports(periodicShape(65, 65)));
  const policy::SigmoidGaussianPolicy p(too_many, Eigen::VectorXd::Zero(too_many.parameterCount()));
  EXPECT_THROW(BatchPolicy{p}, std::invalid_argument);
  EpisodeColumnStore store(2, 2);
  Rng rng(1);
  EXPECT_THROW(store.set(0, randomEpisode(3, 2, 4, rng)), std::invalid_argument);
  for (const KernelPath path : {KernelPath::avx512})
    if (!kernelPathAvailable(path)) {
      EXPECT_THROW(setKernelPath(path), std::invalid_argument);
    }
}

}  // namespace
}  // namespace crawler::is
