#include "crawler/ga/undx.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace crawler::ga {
namespace {

struct Stats {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

Stats sampleStats(const Eigen::VectorXd& p1, const Eigen::VectorXd& p2, const Eigen::VectorXd& p3,
                  int n, std::uint64_t seed) {
  core::Rng rng(seed);
  const Eigen::Index d = p1.size();
  Eigen::VectorXd s = Eigen::VectorXd::Zero(d);
  Eigen::MatrixXd ss = Eigen::MatrixXd::Zero(d, d);
  const UndxConfig cfg;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd c = undx(p1, p2, p3, cfg, rng);
    s += c;
    ss += c * c.transpose();
  }
  Stats st;
  st.mean = s / n;
  st.cov = ss / n - st.mean * st.mean.transpose();
  return st;
}

TEST(Undx, MeanAtMidpointAndVariancesAlongAndAcrossTheAxis) {
  const int dim = 6, n = 100000;
  Eigen::VectorXd p1(dim), p2(dim), p3(dim);
  p1 << 0.1, -0.4, 1.0, 0.3, 0.0, 2.0;
  p2 << 1.3, 0.2, 0.5, -0.6, 0.4, 1.0;
  p3 << -1.0, 1.5, 0.2, 0.9, -0.7, 0.0;
  const Stats st = sampleStats(p1, p2, p3, n, 31);
  const Eigen::VectorXd m = 0.5 * (p1 + p2), d = p2 - p1, e1 = d.normalized();
  const Eigen::VectorXd r = p3 - p1;
  const Eigen::VectorXd perp = r - r.dot(e1) * e1;
  const double big_d = perp.norm();
  const double var_along = 0.25 * d.squaredNorm();              // alpha^2 |d|^2
  const double var_across = 0.35 * 0.35 * big_d * big_d / dim;  // beta^2 D^2 / n
  // mean: 5 standard errors in each coordinate
  for (int k = 0; k < dim; ++k)
    EXPECT_NEAR(st.mean(k), m(k), 5.0 * std::sqrt(st.cov(k, k) / n)) << "coordinate " << k;
  // variance along e1 and along one orthogonal direction (the perpendicular to p3): the relative
  // standard error of a sample variance is sqrt(2/n) = 0.45%; tolerance 3%
  EXPECT_NEAR(e1.dot(st.cov * e1) / var_along, 1.0, 0.03);
  const Eigen::VectorXd u = perp.normalized();
  EXPECT_NEAR(u.dot(st.cov * u) / var_across, 1.0, 0.03);
  // the whole orthogonal complement: total variance (n - 1) beta^2 D^2 / n
  const double total_across = st.cov.trace() - e1.dot(st.cov * e1);
  EXPECT_NEAR(total_across / ((dim - 1) * var_across), 1.0, 0.03);
  // no correlation between the axis and the orthogonal noise
  EXPECT_NEAR(e1.dot(st.cov * u) / std::sqrt(var_along * var_across), 0.0, 0.03);
}

TEST(Undx, DegenerateEqualPrimaryParents) {
  const int dim = 4, n = 100000;
  Eigen::VectorXd p1(dim), p3(dim);
  p1 << 0.5, 0.5, -1.0, 2.0;
  p3 << 1.5, 0.5, -1.0, 2.0;  // D = |p3 - m| = 1
  const Stats st = sampleStats(p1, p1, p3, n, 32);
  const double var = 0.35 * 0.35 / dim;
  for (int k = 0; k < dim; ++k) {
    EXPECT_NEAR(st.mean(k), p1(k), 5.0 * std::sqrt(var / n));
    EXPECT_NEAR(st.cov(k, k) / var, 1.0, 0.03);
  }
  core::Rng rng(1);
  const Eigen::VectorXd c = undx(p1, p1, p1, UndxConfig{}, rng);  // all equal: the child is m
  EXPECT_EQ(c, p1);
  EXPECT_TRUE(undx(p1, p1, p3, UndxConfig{}, rng).allFinite());
}

TEST(Undx, SameSeedSameChildrenAndValidation) {
  Eigen::VectorXd p1 = Eigen::VectorXd::Zero(3), p2 = Eigen::VectorXd::Ones(3),
                  p3 = Eigen::VectorXd::Unit(3, 0);
  core::Rng a(0), b(0);
  const auto ca = undxChildren(p1, p2, p3, 10, UndxConfig{}, a);
  const auto cb = undxChildren(p1, p2, p3, 10, UndxConfig{}, b);
  ASSERT_EQ(ca.size(), 10u);
  for (std::size_t i = 0; i < ca.size(); ++i) EXPECT_EQ(ca[i], cb[i]);
  UndxConfig bad;
  bad.beta = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_THROW(undx(p1, Eigen::VectorXd::Zero(2), p3, UndxConfig{}, a), std::invalid_argument);
}

}  // namespace
}  // namespace crawler::ga
