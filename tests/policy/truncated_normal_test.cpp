#include "crawler/policy/truncated_normal.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

namespace crawler::policy {
namespace {

// Composite Simpson rule on [0, 1].
double simpson(const std::function<double(double)>& f, int intervals = 20000) {
  const double h = 1.0 / intervals;
  double s = f(0.0) + f(1.0);
  for (int i = 1; i < intervals; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return s * h / 3.0;
}

TEST(TruncatedNormal, LogTailMatchesHighPrecision) {
  // references: mpmath at 50 digits
  EXPECT_NEAR(logNormalTail(1.0), -1.8410216450092635058, 1e-14);
  EXPECT_NEAR(logNormalTail(5.0), -15.064998393988725736, 1e-13);
  EXPECT_NEAR(logNormalTail(10.0), -53.231285150512470578, 1e-12);
  EXPECT_NEAR(logNormalTail(30.0), -454.32124395634319711, 1e-11);
  EXPECT_NEAR(logNormalTail(40.0), -804.60844201375378817, 1e-11);
  EXPECT_NEAR(logNormalTail(100.0), -5005.5242086942050886, 1e-10);
  EXPECT_NEAR(logNormalCdf(-40.0), -804.60844201375378817, 1e-11);
  // both branches agree where they meet
  EXPECT_NEAR(logNormalTail(std::nextafter(30.0, 0.0)), logNormalTail(30.0), 1e-11);
}

TEST(TruncatedNormal, QuantileInvertsCdf) {
  for (double p : {1e-300, 1e-100, 1e-20, 1e-5, 0.01, 0.02425, 0.3, 0.5, 0.8, 0.97575, 0.999}) {
    const double x = normalQuantile(p);
    EXPECT_NEAR(std::exp(logNormalCdf(x) - std::log(p)), 1.0, 1e-12) << "p=" << p;
  }
}

TEST(TruncatedNormal, NormaliserMatchesHighPrecisionIncludingTails) {
  struct Case {
    double mu, sigma, log_z;
  };
  // references: mpmath at 50-80 digits
  for (const Case c :
       {Case{0.3, 0.5, -0.43852012041573774075}, Case{-0.5, 0.1, -15.064998393988724297},
        Case{1.5, 0.1, -15.064998393988724297}, Case{0.5, 1.1, -1.0482128022291514978},
        Case{2.0, 0.05, -203.91715537109724168}, Case{-5.0, 0.1, -1254.8313611394199013}}) {
    const double got = truncLogNormaliser(c.mu, c.sigma);
    EXPECT_TRUE(std::isfinite(got));
    EXPECT_NEAR(got, c.log_z, 1e-12 * std::max(1.0, std::abs(c.log_z)))
        << "mu=" << c.mu << " sigma=" << c.sigma;
  }
}

TEST(TruncatedNormal, TabulatedTailAndInsideNormaliserAgreeWithErfc) {
  // the cubic Hermite table against erfc: a dense sweep including the nodes and the end at 9
  double worst_q = 0.0;
  for (int k = 0; k <= 200000; ++k) {
    const double x = 10.0 * k / 200000.0;
    const double exact = 0.5 * std::erfc(x / std::sqrt(2.0));
    worst_q = std::max(worst_q, std::abs(normalUpperTailFast(x) - exact));
  }
  EXPECT_LT(worst_q, 1e-13);
  EXPECT_EQ(normalUpperTailFast(-1.0), normalCdf(1.0));  // below 0: the exact value
  EXPECT_TRUE(std::isnan(normalUpperTailFast(std::nan(""))));
  // log Z for means inside [0, 1] and the policy's sigmas, 0.1 to 1.1
  double worst = 0.0;
  for (int i = 0; i <= 400; ++i)
    for (double sigma : {0.1, 0.1001, 0.137, 0.25, 0.5, 0.8, 1.1}) {
      const double mu = i / 400.0;
      worst = std::max(
          worst, std::abs(truncLogNormaliserInside(mu, sigma) - truncLogNormaliser(mu, sigma)));
    }
  EXPECT_LT(worst, 1e-13);
  EXPECT_EQ(truncLogNormaliserInside(1.5, 0.1), truncLogNormaliser(1.5, 0.1));  // outside: exact
}

TEST(TruncatedNormal, DensityIntegratesToOne) {
  for (double mu : {-0.5, 0.0, 0.2, 0.5, 0.9, 1.3}) {
    for (double sigma : {0.1, 0.3, 1.1}) {
      const double total =
          simpson([&](double a) { return std::exp(truncLogDensity(a, mu, sigma)); });
      EXPECT_NEAR(total, 1.0, 1e-8) << "mu=" << mu << " sigma=" << sigma;
    }
  }
  EXPECT_EQ(truncLogDensity(-1e-9, 0.5, 0.2), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(truncLogDensity(1.0 + 1e-9, 0.5, 0.2), -std::numeric_limits<double>::infinity());
}

TEST(TruncatedNormal, MomentsMatchQuadrature) {
  for (double mu : {-0.3, 0.25, 0.8}) {
    for (double sigma : {0.1, 0.4, 1.1}) {
      auto f = [&](double a) { return std::exp(truncLogDensity(a, mu, sigma)); };
      const double m1 = simpson([&](double a) { return a * f(a); });
      const double m2 = simpson([&](double a) { return a * a * f(a); });
      const TruncMoments m = truncMoments(mu, sigma);
      EXPECT_NEAR(m.mean, m1, 1e-9);
      EXPECT_NEAR(m.variance, m2 - m1 * m1, 1e-9);
    }
  }
}

TEST(TruncatedNormal, GradientsMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double mu : {-0.4, 0.1, 0.5, 0.95, 1.6}) {
    for (double sigma : {0.1, 0.35, 1.1}) {
      const LogNormaliserGrad gz = truncLogNormaliserGrad(mu, sigma);
      const double fd_mu =
          (truncLogNormaliser(mu + h, sigma) - truncLogNormaliser(mu - h, sigma)) / (2 * h);
      const double fd_sigma =
          (truncLogNormaliser(mu, sigma + h) - truncLogNormaliser(mu, sigma - h)) / (2 * h);
      EXPECT_NEAR(gz.d_mu, fd_mu, 1e-6 * std::max(1.0, std::abs(fd_mu)));
      EXPECT_NEAR(gz.d_sigma, fd_sigma, 1e-6 * std::max(1.0, std::abs(fd_sigma)));
      for (double a : {0.0, 0.3, 0.77, 1.0}) {
        const LogNormaliserGrad g = truncLogDensityGrad(a, mu, sigma);
        const double d_mu =
            (truncLogDensity(a, mu + h, sigma) - truncLogDensity(a, mu - h, sigma)) / (2 * h);
        const double d_sigma =
            (truncLogDensity(a, mu, sigma + h) - truncLogDensity(a, mu, sigma - h)) / (2 * h);
        EXPECT_NEAR(g.d_mu, d_mu, 1e-5 * std::max(1.0, std::abs(d_mu)));
        EXPECT_NEAR(g.d_sigma, d_sigma, 1e-5 * std::max(1.0, std::abs(d_sigma)));
      }
    }
  }
}

// CDF of the truncated distribution, from the upper tail (accurate for mu far below 0).
double truncCdf(double x, double mu, double sigma) {
  const double a = -mu / sigma, b = (1.0 - mu) / sigma, z = (x - mu) / sigma;
  if (a >= 0.0) {
    const double qa = logNormalTail(a), qb = logNormalTail(b), qz = logNormalTail(z);
    return (1.0 - std::exp(qz - qa)) / (1.0 - std::exp(qb - qa));
  }
  return (normalCdf(z) - normalCdf(a)) / (normalCdf(b) - normalCdf(a));
}

double ksStatistic(std::vector<double> x, double mu, double sigma) {
  std::sort(x.begin(), x.end());
  const double n = double(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = truncCdf(x[i], mu, sigma);
    d = std::max({d, f - double(i) / n, double(i + 1) / n - f});
  }
  return d;
}

TEST(TruncatedNormal, ResamplingSamplerPassesKolmogorovSmirnov) {
  core::Rng rng(11);
  const int n = 10000;
  for (double mu : {0.05, 0.5, 0.97}) {
    for (double sigma : {0.1, 0.6, 1.1}) {
      std::vector<double> x(n);
      int fallbacks = 0;
      for (double& v : x) {
        bool fb = false;
        v = sampleTruncNormal(mu, sigma, rng, 64, &fb);
        fallbacks += fb;
        ASSERT_GE(v, 0.0);
        ASSERT_LE(v, 1.0);
      }
      EXPECT_EQ(fallbacks, 0);
      EXPECT_LT(ksStatistic(x, mu, sigma), 1.63 / std::sqrt(double(n)))
          << "mu=" << mu << " sigma=" << sigma;
    }
  }
}

TEST(TruncatedNormal, InverseCdfFallbackPassesKolmogorovSmirnovInTails) {
  core::Rng rng(12);
  const int n = 10000;
  // (mu, sigma): centre, lower tail, deep upper tail where resampling would never succeed
  for (auto [mu, sigma] :
       {std::pair{0.4, 0.3}, std::pair{-1.0, 0.1}, std::pair{1.8, 0.2}, std::pair{-3.0, 0.1}}) {
    std::vector<double> x(n);
    for (double& v : x) {
      bool fb = false;
      v = sampleTruncNormal(mu, sigma, rng, 0, &fb);  // no tries: always the fallback
      ASSERT_TRUE(fb);
      ASSERT_GE(v, 0.0);
      ASSERT_LE(v, 1.0);
    }
    EXPECT_LT(ksStatistic(x, mu, sigma), 1.63 / std::sqrt(double(n)))
        << "mu=" << mu << " sigma=" << sigma;
  }
}

TEST(TruncatedNormal, QuantileIsMonotoneAndCoversTheInterval) {
  double prev = -1.0;
  for (int i = 0; i <= 1000; ++i) {
    const double q = truncQuantile(std::min(i / 1000.0, 1.0 - 1e-16), 0.2, 0.3);
    EXPECT_GE(q, prev);
    prev = q;
  }
  EXPECT_NEAR(truncQuantile(0.0, 0.2, 0.3), 0.0, 1e-12);
  EXPECT_NEAR(truncQuantile(1.0 - 1e-16, 0.2, 0.3), 1.0, 1e-9);
}

}  // namespace
}  // namespace crawler::policy
