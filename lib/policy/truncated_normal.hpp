// The normal distribution N(mu, sigma^2) truncated to [0, 1]: the density of an action that is
// resampled until it falls in range (paper 4.2). Everything in log space; the normaliser
// Z = Phi((1-mu)/sigma) - Phi(-mu/sigma) is computed from erfc on the side of the tail, so it
// stays accurate (relative error ~1e-15) when the interval lies far in a tail.
#pragma once

#include "crawler/core/random.hpp"

namespace crawler::policy {

constexpr double kLogSqrt2Pi = 0.918938533204672741780329736406;  // log(sqrt(2 pi))

double normalCdf(double x);       // Phi(x)
double logNormalCdf(double x);    // log Phi(x), accurate for x -> -inf
double logNormalTail(double x);   // log(1 - Phi(x)), accurate for x -> +inf
double normalQuantile(double p);  // Phi^{-1}(p), p in (0, 1); relative error ~1e-15

// log Z(mu, sigma) over [0, 1], sigma > 0.
double truncLogNormaliser(double mu, double sigma);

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
