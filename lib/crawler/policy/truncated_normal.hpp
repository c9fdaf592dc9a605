// The normal distribution N(mu, sigma^2) truncated to [0, 1]: the density of an action that is
// resampled until it falls in range (paper 4.2). Everything in log space; the normaliser
// Z = Phi((1-mu)/sigma) - Phi(-mu/sigma) is computed from erfc on the side of the tail, so it
// stays accurate (relative error ~1e-15) when the interval lies far in a tail.
#pragma once

#include <cmath>
#include <cstddef>

#include "crawler/core/random.hpp"

namespace crawler::policy {

constexpr double kLogSqrt2Pi = 0.918938533204672741780329736406;  // log(sqrt(2 pi))

double normalCdf(double x);       // Phi(x)
double logNormalCdf(double x);    // log Phi(x), accurate for x -> -inf
double logNormalTail(double x);   // log(1 - Phi(x)), accurate for x -> +inf
double normalQuantile(double p);  // Phi^{-1}(p), p in (0, 1); relative error ~1e-15

// log Z(mu, sigma) over [0, 1], sigma > 0.
double truncLogNormaliser(double mu, double sigma);

// Q(x) = 1 - Phi(x) for x >= 0 from a table (cubic Hermite on a grid of 1/512 over [0, 9], with
// Q' = -phi exact at the nodes; 0 beyond 9, where Q < 1.2e-19 vanishes against 1 in every use
// here): absolute error below 1e-13 (tested), a table lookup instead of an erfc.
inline double normalUpperTailFast(double x);
// Z(mu, sigma), the mass of N(mu, sigma^2) inside [0, 1], for 0 <= mu <= 1, given 1 / sigma:
// 1 - Q(mu / sigma) - Q((1 - mu) / sigma) from normalUpperTailFast. The sigmoid-Gaussian's
// likelihood kernel multiplies these and takes one logarithm per episode.
inline double truncMassInside(double mu, double inv_sigma);
// log Z(mu, sigma) for a mean inside the interval, 0 <= mu <= 1 (the sigmoid-Gaussian's means):
// log(1 - Q(mu/sigma) - Q((1-mu)/sigma)) from normalUpperTailFast, within 1e-13 of
// truncLogNormaliser. The importance-sampling likelihoods evaluate it for every step of every
// stored episode under every policy they value.
inline double truncLogNormaliserInside(double mu, double sigma);

namespace detail {
struct TailNode {
  double q, hdq;  // Q(x_k) and h Q'(x_k) = -h phi(x_k), x_k = k h
};
constexpr int kTailPerUnit = 512;  // 1 / h
constexpr double kTailEnd = 9.0;
extern const TailNode* const kTailNodes;  // (kTailEnd kTailPerUnit + 1) nodes
}  // namespace detail

inline double normalUpperTailFast(double x) {
  if (!(x >= 0.0 && x < detail::kTailEnd)) return x >= detail::kTailEnd ? 0.0 : normalCdf(-x);
  const double s = x * detail::kTailPerUnit;
  const auto k = static_cast<std::size_t>(s);
  const double t = s - double(k), t2 = t * t, t3 = t2 * t;
  const detail::TailNode& a = detail::kTailNodes[k];
  const detail::TailNode& b = detail::kTailNodes[k + 1];
  // cubic Hermite basis h00, h10, h01, h11
  return (2 * t3 - 3 * t2 + 1) * a.q + (t3 - 2 * t2 + t) * a.hdq + (3 * t2 - 2 * t3) * b.q +
         (t3 - t2) * b.hdq;
}

inline double truncMassInside(double mu, double inv_sigma) {
  return 1.0 - (normalUpperTailFast(mu * inv_sigma) + normalUpperTailFast((1.0 - mu) * inv_sigma));
}

inline double truncLogNormaliserInside(double mu, double sigma) {
  if (!(mu >= 0.0 && mu <= 1.0)) return truncLogNormaliser(mu, sigma);
  return std::log(truncMassInside(mu, 1.0 / sigma));
}

// d log Z / d mu and d log Z / d sigma.
struct LogNormaliserGrad {
  double d_mu = 0.0;
  double d_sigma = 0.0;
};
LogNormaliserGrad truncLogNormaliserGrad(double mu, double sigma);

// log density of the truncated normal at a; -inf outside [0, 1].
double truncLogDensity(double a, double mu, double sigma);

// Gradient of truncLogDensity(a, mu, sigma) with respect to (mu, sigma), log Z included.
LogNormaliserGrad truncLogDensityGrad(double a, double mu, double sigma);

// Mean and variance of the truncated distribution.
struct TruncMoments {
  double mean = 0.0;
  double variance = 0.0;
};
TruncMoments truncMoments(double mu, double sigma);

// Draws from the truncated normal. First by resampling N(mu, sigma^2) until the value lies in
// [0, 1], at most `max_tries` times (the paper's method); if every try falls outside, by exact
// inversion of the truncated CDF. Both paths sample the same distribution, so
// truncLogDensity is the exact density of what this returns. `used_fallback` reports the path.
double sampleTruncNormal(double mu, double sigma, core::Rng& rng, int max_tries = 64,
                         bool* used_fallback = nullptr);

// The inverse-CDF sampler alone (what the fallback uses): u in [0, 1) -> value in [0, 1].
double truncQuantile(double u, double mu, double sigma);

}  // namespace crawler::policy
