#include "crawler/ga/mgg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

namespace crawler::ga {
namespace {

TEST(Mgg, LinearRankWeights) {
  EXPECT_EQ(linearRankWeight(1, 12), 0.0);
  EXPECT_EQ(linearRankWeight(2, 12), 12.0);
  EXPECT_EQ(linearRankWeight(12, 12), 2.0);
}

TEST(Mgg, BestAlwaysSurvivesAndSecondFollowsLinearRanking) {
  // a family of C + 2 = 12 with values in scrambled order
  const std::vector<double> values = {0.3,  -1.0, 2.5, 0.7, 0.1,  1.9,
                                      -0.2, 0.8,  0.0, 1.1, -3.0, 0.4};
  const int n = int(values.size());
  const std::vector<int> order = rankOrder(values);
  std::vector<int> rank_of(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) rank_of[std::size_t(order[std::size_t(r)])] = r + 1;
  core::Rng rng(41);
  const int draws = 120000;
  std::vector<int> counts(std::size_t(n + 1), 0);
  for (int k = 0; k < draws; ++k) {
    const Survivors s = selectSurvivors(values, rng);
    ASSERT_EQ(s.best, 2);  // the 2.5
    ASSERT_NE(s.second, s.best);
    ++counts[std::size_t(rank_of[std::size_t(s.second)])];
  }
  double total_w = 0.0;
  for (int r = 2; r <= n; ++r) total_w += linearRankWeight(r, n);
  double chi2 = 0.0;
  for (int r = 2; r <= n; ++r) {
    const double expected = draws * linearRankWeight(r, n) / total_w;
    chi2 += (counts[std::size_t(r)] - expected) * (counts[std::size_t(r)] - expected) / expected;
  }
  EXPECT_LT(chi2, 23.21);  // chi-square, 10 degrees of freedom, 1% level
}

TEST(Mgg, RouletteFrequencies) {
  const std::vector<double> w = {1.0, 0.0, 3.0, 6.0};
  core::Rng rng(42);
  const int draws = 100000;
  std::vector<int> counts(4, 0);
  for (int k = 0; k < draws; ++k) ++counts[std::size_t(roulette(w, rng))];
  EXPECT_EQ(counts[1], 0);
  double chi2 = 0.0;
  for (std::size_t i : {0u, 2u, 3u}) {
    const double e = draws * w[i] / 10.0;
    chi2 += (counts[i] - e) * (counts[i] - e) / e;
  }
  EXPECT_LT(chi2, 9.21);  // 2 degrees of freedom, 1% level
  EXPECT_THROW(roulette({0.0, 0.0}, rng), std::invalid_argument);
}

TEST(Mgg, ParentsAreDistinctAndUniform) {
  core::Rng rng(43);
  const int n = 10, draws = 60000;
  std::vector<int> counts(std::size_t(n), 0);
  for (int k = 0; k < draws; ++k) {
    const auto p = pickParents(n, rng);
    ASSERT_EQ(std::set<int>(p.begin(), p.end()).size(), 3u);
    for (int i : p) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, n);
      ++counts[std::size_t(i)];
    }
  }
  double chi2 = 0.0;
  const double e = 3.0 * draws / n;
  for (int c : counts) chi2 += (c - e) * (c - e) / e;
  EXPECT_LT(chi2, 21.67);  // 9 degrees of freedom, 1% level
  EXPECT_THROW(pickParents(2, rng), std::invalid_argument);
}

TEST(Mgg, NanRanksLastAndTiesKeepFamilyOrder) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<int> order =
      rankOrder({1.0, nan, 3.0, 1.0, -std::numeric_limits<double>::infinity()});
  EXPECT_EQ(order, (std::vector<int>{2, 0, 3, 4, 1}));
}

}  // namespace
}  // namespace crawler::ga
