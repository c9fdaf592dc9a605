#include "crawler/policy/truncated_normal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace crawler::policy {

namespace {

constexpr double kInvSqrt2 = 0.707106781186547524400844362105;

double logPhiDensity(double x) {
  return -0.5 * x * x - kLogSqrt2Pi;
}

// log(exp(x) - exp(y)) for x >= y.
double logDiffExp(double x, double y) {
  if (y == -std::numeric_limits<double>::infinity()) return x;
  return x + std::log1p(-std::exp(y - x));
}

}  // namespace

double normalCdf(double x) {
  return 0.5 * std::erfc(-x * kInvSqrt2);
}

double logNormalTail(double x) {
  if (x < 0.0) return std::log1p(-0.5 * std::erfc(-x * kInvSqrt2));
  if (x < 30.0) return std::log(0.5 * std::erfc(x * kInvSqrt2));
  // asymptotic series of the Mills ratio; at x >= 30 the truncation error is below 1e-16
  const double r = 1.0 / (x * x);
  const double series = 1.0 - r * (1.0 - 3.0 * r * (1.0 - 5.0 * r * (1.0 - 7.0 * r)));
  return logPhiDensity(x) - std::log(x) + std::log(series);
}

double logNormalCdf(double x) {
  return logNormalTail(-x);
}

double normalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    if (p == 0.0) return -std::numeric_limits<double>::infinity();
    if (p == 1.0) return std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::quiet_NaN();
  }
  // Acklam's rational approximation (relative error 1.15e-9) ...
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  const double plow = 0.02425;
  double x;
  if (p < plow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - plow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // ... refined by Halley steps on the CDF, computed on the side of the smaller tail.
  for (int it = 0; it < 2; ++it) {
    double e;
    if (x < 0.0) {
      e = normalCdf(x) - p;
    } else {
      e = (1.0 - p) - 0.5 * std::erfc(x * kInvSqrt2);  // Phi(x) - p = (1 - p) - Q(x)
    }
    const double u = e * std::exp(-logPhiDensity(x));
    x = x - u / (1.0 + 0.5 * x * u);
  }
  return x;
}

double truncLogNormaliser(double mu, double sigma) {
  const double a = -mu / sigma;
  const double b = (1.0 - mu) / sigma;
  if (a >= 0.0) return logDiffExp(logNormalTail(a), logNormalTail(b));  // upper tail
  if (b <= 0.0) return logDiffExp(logNormalCdf(b), logNormalCdf(a));    // lower tail
  // interval straddles the mean: Z = 1 - Phi(a) - (1 - Phi(b))
  return std::log1p(-(0.5 * std::erfc(-a * kInvSqrt2) + 0.5 * std::erfc(b * kInvSqrt2)));
}

namespace {

std::vector<detail::TailNode> makeTailNodes() {
  const int n = static_cast<int>(detail::kTailEnd) * detail::kTailPerUnit + 1;
  const double h = 1.0 / detail::kTailPerUnit;
  std::vector<detail::TailNode> nodes(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double x = k * h;
    nodes[std::size_t(k)] = {0.5 * std::erfc(x * kInvSqrt2), -h * std::exp(logPhiDensity(x))};
  }
  return nodes;
}

const std::vector<detail::TailNode> kTailTable = makeTailNodes();

}  // namespace

const detail::TailNode* const detail::kTailNodes = kTailTable.data();

LogNormaliserGrad truncLogNormaliserGrad(double mu, double sigma) {
  const double a = -mu / sigma;
  const double b = (1.0 - mu) / sigma;
  const double log_z = truncLogNormaliser(mu, sigma);
  const double ra = std::exp(logPhiDensity(a) - log_z);  // phi(a) / Z
  const double rb = std::exp(logPhiDensity(b) - log_z);  // phi(b) / Z
  LogNormaliserGrad g;
  g.d_mu = (ra - rb) / sigma;
  g.d_sigma = (a * ra - b * rb) / sigma;
  return g;
}

double truncLogDensity(double a, double mu, double sigma) {
  if (!(a >= 0.0 && a <= 1.0)) return -std::numeric_limits<double>::infinity();
  const double z = (a - mu) / sigma;
  return -0.5 * z * z - std::log(sigma) - kLogSqrt2Pi - truncLogNormaliser(mu, sigma);
}

LogNormaliserGrad truncLogDensityGrad(double a, double mu, double sigma) {
  const double z = (a - mu) / sigma;
  const LogNormaliserGrad gz = truncLogNormaliserGrad(mu, sigma);
  LogNormaliserGrad g;
  g.d_mu = z / sigma - gz.d_mu;
  g.d_sigma = (z * z - 1.0) / sigma - gz.d_sigma;
  return g;
}

TruncMoments truncMoments(double mu, double sigma) {
  const double a = -mu / sigma;
  const double b = (1.0 - mu) / sigma;
  const double log_z = truncLogNormaliser(mu, sigma);
  const double ra = std::exp(logPhiDensity(a) - log_z);
  const double rb = std::exp(logPhiDensity(b) - log_z);
  const double shift = ra - rb;
  TruncMoments m;
  m.mean = mu + sigma * shift;
  m.variance = sigma * sigma * (1.0 + a * ra - b * rb - shift * shift);
  return m;
}

double truncQuantile(double u, double mu, double sigma) {
  const double a = -mu / sigma;
  const double b = (1.0 - mu) / sigma;
  double z;
  if (a >= 0.0) {
    // upper tail: invert the survival function, Q(z) = Q(a) - u (Q(a) - Q(b))
    const double qa = logNormalTail(a), qb = logNormalTail(b);
    const double log_q = qa + std::log1p(-u * -std::expm1(qb - qa));
    z = -normalQuantile(std::exp(log_q));
    if (!std::isfinite(z)) z = a;
  } else {
    const double pa = logNormalCdf(a), pb = logNormalCdf(b);
    const double log_p = pa + std::log1p(u * std::expm1(pb - pa));
    z = normalQuantile(std::exp(log_p));
    if (!std::isfinite(z)) z = a;
  }
  return std::clamp(mu + sigma * z, 0.0, 1.0);
}

double sampleTruncNormal(double mu, double sigma, core::Rng& rng, int max_tries, bool* used_fallback) {
  for (int t = 0; t < max_tries; ++t) {
    const double x = mu + sigma * core::standardNormal(rng);
    if (x >= 0.0 && x <= 1.0) {
      if (used_fallback) *used_fallback = false;
      return x;
    }
  }
  if (used_fallback) *used_fallback = true;
  return truncQuantile(core::uniform01(rng), mu, sigma);
}

}  // namespace crawler::policy
