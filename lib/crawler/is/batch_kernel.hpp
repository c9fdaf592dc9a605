// The batch likelihood kernel: log Pr of many (policy, episode) pairs of the paper's
// sigmoid-Gaussian class, or of the periodic class, in single precision, 16 lanes at a time. Plain
// data in, no Eigen and no inline library code, because the kernel's source is compiled twice
// (batch_kernel_body.inc): for any CPU and with AVX-512; a function is picked at run time from the
// CPU. Both compile the same IEEE operations in the same order (no FMA contraction, table look-ups
// exact), so they give the same bits, and a lane's value does not depend on the other lanes. (An
// AVX2 build of the same source was tried: GCC 12 made it slower than the portable one, 345 against
// 274 us per 1000-episode column.)
//
// Arithmetic, per action dimension i of decision t (float unless said):
//   u = bias_i + sum_k wx(i, k) x_k;   mu = 1 / (1 + exp(-u))   (own exp and reciprocal, ~2 ulp)
//   z = (a - mu) inv_sigma_i;          q += -z^2 / 2 - lsn_i    (lsn = log(sigma sqrt(2 pi)))
//   Z(mu) from the policy's table:     32 pieces over [0, 1], degree 5 in the local coordinate
//   log Pr = -inf when an action is outside [0, 1] (or NaN): known from the episode alone
// The periodic class (policy/periodic_gaussian.hpp) is the same with its phase in u:
//   u = bias_i + h_i1 sin(wt) + h_i2 cos(wt) + h_i3 sin(2wt) + h_i4 cos(2wt)
//       + sum_{k >= J} wx(i, k) x_k                               (the touch bits only)
// where sin(wt), cos(wt) come from the kernel's own double-precision sine and cosine (a
// Cody-Waite reduction by pi/2 in three parts, exact while wt / (pi/2) < 2^20, then fdlibm's
// polynomials), sin(2wt) = 2 s c and cos(2wt) = (c - s)(c + s) in double, each rounded to float
// once; w is the sum of two floats (the policy's w to about 2^-48 of it), so both forms compute
// the same phase. (Tested through the likelihoods, up to wt = 600 rad.)
// per decision the lanes still running (t < steps) add q to a double sum and multiply the Z's
// into a float product, which is logged (own log, in double) and folded into the sum before it
// could underflow (Z >= 0.318 for every sigma of the class, so 72 factors stay normal), and at
// the end: log Pr = sum - log(product).
#pragma once

#include <cstdint>

namespace crawler::is::kernel {

constexpr int kLanes = 16;
constexpr int kZPieces = 32;   // Z(mu) pieces over [0, 1]
constexpr int kZCoefs = 6;     // per piece, highest degree first
constexpr int kMaxJoints = 64;  // J above this: the caller uses the reference kernel
constexpr int kFoldFactors = 72;

// One policy, rounded to float (is/batch_likelihood.hpp builds it).
struct PolicyTables {
  int observation_size = 0;      // S
  int action_size = 0;           // J
  const float* wx = nullptr;     // J x S, wx[i * S + k]
  const float* bias = nullptr;   // J
  const float* inv_sigma = nullptr;  // J
  const float* lsn = nullptr;    // J
  const float* zc = nullptr;     // J x kZCoefs x kZPieces: zc[(i * kZCoefs + c) * kZPieces + p]
  // The periodic class when set (above): its harmonic weights and its w as two floats.
  // J x 4: harmonic[i * 4 + c], c: sin wt, cos wt, sin 2wt, cos 2wt
  const float* harmonic = nullptr;
  const float* omega = nullptr;     // 2: w = omega[0] + omega[1], summed in double
};
constexpr int kHarmonics = 4;

// Episodes side by side: lane e of (decision t, observation k) at obs[(t * S + k) * lanes + e].
struct EpisodeColumns {
  int observation_size = 0;
  int action_size = 0;
  int steps = 0;   // T: decisions stored per lane
  int lanes = 0;   // a multiple of kLanes
  const float* obs = nullptr;    // T x S x lanes
  const float* act = nullptr;    // T x J x lanes
  const std::int32_t* length = nullptr;  // lanes: decisions of each episode (0: an empty lane)
  const std::int32_t* outside = nullptr;  // lanes: 1 when an action is outside [0, 1] (or NaN)
};

// One episode, decision-major: obs[t * S + k], act[t * J + i].
struct EpisodeRow {
  int observation_size = 0;
  int action_size = 0;
  int steps = 0;
  const float* obs = nullptr;
  const float* act = nullptr;
  int outside = 0;  // 1 when an action is outside [0, 1] (or NaN)
};

// out[e] = log Pr(episode e | policy) for every lane e.
void columnGeneric(const PolicyTables& policy, const EpisodeColumns& episodes, double* out);
void columnAvx512(const PolicyTables& policy, const EpisodeColumns& episodes, double* out);
// Policies side by side for rows, in blocks of kLanes: block b starts at
// packed + b * rowBlockFloats(S, J, periodic) and holds, per parameter, the kLanes policies'
// values: wx (J S: i * S + k), bias, inv_sigma, lsn (J each), for the periodic class harmonic
// (J kHarmonics: i * kHarmonics + c) and omega (2), then zc (J kZCoefs kZPieces).
// out[j] = log Pr(episode | policy j) for j < n (lanes past n are computed and dropped).
constexpr int rowHarmonics(int s, int j) { return j * (s + 3); }  // offsets, in parameters
constexpr int rowOmega(int s, int j) { return rowHarmonics(s, j) + j * kHarmonics; }
constexpr int rowParameters(int s, int j, bool periodic) {  // per lane, before zc
  return periodic ? rowOmega(s, j) + 2 : rowHarmonics(s, j);
}
constexpr int rowBlockFloats(int s, int j, bool periodic) {
  return (rowParameters(s, j, periodic) + j * kZCoefs * kZPieces) * kLanes;
}
// For the periodic class, `phases` may hold every block's phases for its first phase_steps
// decisions, as rowPhases writes them (null or 0: none); the later ones are computed. The bits
// are the same either way.
void rowGeneric(const float* packed, int n, const EpisodeRow& episode, bool periodic,
                const float* phases, int phase_steps, double* out);
void rowAvx512(const float* packed, int n, const EpisodeRow& episode, bool periodic,
               const float* phases, int phase_steps, double* out);
// The phases of the kLanes policies of one periodic block (packed as above) at decisions
// 0 .. steps - 1: out[(t * kHarmonics + c) * kLanes + l], c: sin wt, cos wt, sin 2wt, cos 2wt.
constexpr int rowPhaseFloats(int steps) { return steps * kHarmonics * kLanes; }
void rowPhasesGeneric(const float* block, int s, int j, int steps, float* out);
void rowPhasesAvx512(const float* block, int s, int j, int steps, float* out);

}  // namespace crawler::is::kernel
