#include "crawler/core/random.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

namespace crawler::core {
namespace {

// Standard normal CDF (the test's own, so core's test needs no other module).
double normalCdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

TEST(Random, StandardNormalMoments) {
  Rng rng(0);  // seed 0 is an ordinary seed
  const int n = 200000;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = standardNormal(rng);
    s1 += z;
    s2 += z * z;
    s3 += z * z * z;
    s4 += z * z * z * z;
  }
  // standard errors: mean 0.0022, variance 0.0032, skew 0.0055, 4th moment 0.022
  EXPECT_NEAR(s1 / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.015);
  EXPECT_NEAR(s3 / n, 0.0, 0.025);
  EXPECT_NEAR(s4 / n, 3.0, 0.1);
}

TEST(Random, StandardNormalPassesKolmogorovSmirnov) {
  Rng rng(42);
  const int n = 20000;
  std::vector<double> z(n);
  for (double& v : z) v = standardNormal(rng);
  std::sort(z.begin(), z.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f = normalCdf(z[std::size_t(i)]);
    d = std::max({d, f - double(i) / n, double(i + 1) / n - f});
  }
  EXPECT_LT(d, 1.63 / std::sqrt(double(n)));  // KS critical value at the 1% level
}

TEST(Random, UniformIndexChiSquare) {
  Rng rng(7);
  const int k = 7, n = 70000;
  std::vector<int> counts(k, 0);
  for (int i = 0; i < n; ++i) ++counts[std::size_t(uniformIndex(rng, k))];
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - n / double(k)) * (c - n / double(k)) / (n / double(k));
  EXPECT_LT(chi2, 16.81);  // chi-square, 6 degrees of freedom, 1% level
}

TEST(Random, Uniform01InRange) {
  Rng rng(3);
  for (int i = 0; i < 10000; ++i) {
    const double u = uniform01(rng), v = uniformOpen01(rng);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    EXPECT_GT(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
}

TEST(Random, EngineStateRoundTripContinuesIdentically) {
  Rng a(123);
  for (int i = 0; i < 17; ++i) standardNormal(a);
  std::stringstream s;
  s << a;
  Rng b;
  s >> b;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(standardNormal(a), standardNormal(b));
}

TEST(Random, MixSeedSeparatesStreams) {
  EXPECT_NE(mixSeed(0, 0), mixSeed(0, 1));
  EXPECT_NE(mixSeed(0, 0), mixSeed(1, 0));
  EXPECT_EQ(mixSeed(5, 2), mixSeed(5, 2));
}

}  // namespace
}  // namespace crawler::core

namespace crawler::core {
namespace {

TEST(Streams, EveryNamedStreamHasItsOwnId) {
  const std::vector<std::uint64_t> ids(std::begin(stream::kAll), std::end(stream::kAll));
  std::vector<std::uint64_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end())
      << "two named streams share an id: their draws from one seed would be the same";
  EXPECT_EQ(ids.size(), 11u) << "a stream added to random.hpp belongs in stream::kAll too";
  // distinct ids give distinct engines for one seed
  Rng a(mixSeed(3, stream::kLearner)), b(mixSeed(3, stream::kGaitNoise));
  EXPECT_NE(a(), b());
}

}  // namespace
}  // namespace crawler::core
