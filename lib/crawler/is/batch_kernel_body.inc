// The batch kernel's body (is/batch_kernel.hpp), included by batch_kernel_generic.cpp and
// batch_kernel_avx512.cpp with CRAWLER_KERNEL_SUFFIX naming the functions. Everything here has
// internal linkage: the two object files must not share inline code compiled for different CPUs.
#include <cstdint>
#include <cstring>

#include "crawler/is/batch_kernel.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#define CRAWLER_KERNEL_CAT2(a, b) a##b
#define CRAWLER_KERNEL_CAT(a, b) CRAWLER_KERNEL_CAT2(a, b)

namespace crawler::is::kernel {
namespace {

typedef float vf __attribute__((vector_size(4 * kLanes)));
typedef std::int32_t vi __attribute__((vector_size(4 * kLanes)));
typedef double vd __attribute__((vector_size(8 * kLanes)));
typedef std::int64_t vl __attribute__((vector_size(8 * kLanes)));

inline vf splat(float x) { return vf{} + x; }
inline vd splatd(double x) { return vd{} + x; }
inline vf loadf(const float* p) {
  vf v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class To, class From>
inline To bits(const From& v) {
  static_assert(sizeof(To) == sizeof(From));
  To t;
  std::memcpy(&t, &v, sizeof t);
  return t;
}

// exp(x) in float: Cody-Waite reduction by ln 2, a degree-7 polynomial, 2^n by exponent bits.
inline vf expf16(vf x) {
  x = x < -87.0f ? splat(-87.0f) : x;
  x = x > 87.0f ? splat(87.0f) : x;
  const vf kf = x * 1.44269504088896341f + 12582912.0f;  // 1.5 * 2^23: rounds n to an integer
  const vf n = kf - 12582912.0f;
  vf r = x - n * 0.693359375f;
  r = r - n * -2.12194440054690583e-4f;
  // Cephes' expf polynomial on |r| <= ln(2) / 2 (relative error 1.7e-7), by Estrin's scheme:
  // short dependency chains, since the kernel is bound by their latency
  const vf r2 = r * r, r4 = r2 * r2;
  const vf p01 = 1.9875691500e-4f * r + 1.3981999507e-3f;
  const vf p23 = 8.3334519073e-3f * r + 4.1665795894e-2f;
  const vf p45 = 1.6666665459e-1f * r + 5.0000001201e-1f;
  const vf p = ((p01 * r4 + p23 * r2) + p45) * r2 + r + 1.0f;
  const vi e = (bits<vi>(kf) - 0x4B400000 + 127) << 23;
  return p * bits<vf>(e);
}

// log(x) in double for normal x > 0: x = 2^e m, m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s).
inline vd logd16(vd x) {
  const vl b = bits<vl>(x);
  vl e = ((b >> 52) & 0x7FF) - 1023;
  vd m = bits<vd>((b & 0x000FFFFFFFFFFFFFLL) | 0x3FF0000000000000LL);
  const vl big = m > 1.41421356237309505;
  m = big ? m * 0.5 : m;
  e = big ? e + 1 : e;
  const vd ed = bits<vd>(e + 0x4338000000000000LL) - 6755399441055744.0;  // 1.5 * 2^52 + e, exact
  const vd s = (m - 1.0) / (m + 1.0), s2 = s * s;
  vd p = splatd(1.0 / 21);
  p = p * s2 + 1.0 / 19;
  p = p * s2 + 1.0 / 17;
  p = p * s2 + 1.0 / 15;
  p = p * s2 + 1.0 / 13;
  p = p * s2 + 1.0 / 11;
  p = p * s2 + 1.0 / 9;
  p = p * s2 + 1.0 / 7;
  p = p * s2 + 1.0 / 5;
  p = p * s2 + 1.0 / 3;
  p = p * s2 + 1.0;
  return ed * 6.93147180369123816490e-01 + (ed * 1.90821492927058770002e-10 + 2.0 * s * p);
}

inline vd widen(vf v) { return __builtin_convertvector(v, vd); }

// 1 / d for d >= 1 by Newton's iteration from an exponent-bits guess (three steps: relative error
// 12 % -> 1.5 % -> 2e-4 -> 5e-8): multiplies instead of a divide, which holds one port for about
// ten cycles per vector.
inline vf reciprocal(vf d) {
  vf r = bits<vf>(0x7EF311C3 - bits<vi>(d));
  r = r * (2.0f - d * r);
  r = r * (2.0f - d * r);
  r = r * (2.0f - d * r);
  return r;
}

// The periodic class's phase at decision t (is/batch_kernel.hpp), per lane: w t reduced by pi/2
// in three parts (fdlibm's pio2_1, pio2_2, pio2_3: n pio2_k is exact while n < 2^20), fdlibm's
// sine and cosine polynomials on |r| <= pi/4, the quadrant from n's low bits, the second harmonic
// by the double-angle formulas, each rounded to float once.
struct Phase {
  vf s1, c1, s2, c2;
};
inline Phase phaseAt(vd omega, int t) {
  const vd x = omega * double(t);
  const vd kd = x * 6.36619772367581382433e-01 + 6755399441055744.0;  // 1.5 * 2^52: rounds n
  const vd n = kd - 6755399441055744.0;
  vd r = x - n * 1.57079632673412561417e+00;
  r = r - n * 6.07710050630396597660e-11;
  r = r - n * 2.02226624871116645580e-21;
  const vd z = r * r;
  vd sp = 1.58969099521155010221e-10 * z - 2.50507602534068634195e-08;
  sp = sp * z + 2.75573137070700676789e-06;
  sp = sp * z - 1.98412698298579493134e-04;
  sp = sp * z + 8.33333333332248946124e-03;
  sp = sp * z - 1.66666666666666324348e-01;
  const vd sn = r + r * z * sp;
  vd cp = -1.13596475577881948265e-11 * z + 2.08757232129817482790e-09;
  cp = cp * z - 2.75573143513906633035e-07;
  cp = cp * z + 2.48015872894767294178e-05;
  cp = cp * z - 1.38888888888741095749e-03;
  cp = cp * z + 4.16666666666666019037e-02;
  const vd cs = (1.0 - 0.5 * z) + z * z * cp;
  const vl q = bits<vl>(kd) & 3;  // n mod 4
  const vd sw = (q & 1) != 0 ? cs : sn, cw = (q & 1) != 0 ? sn : cs;
  const vd sine = (q & 2) != 0 ? -sw : sw;
  const vd cosine = ((q + 1) & 2) != 0 ? -cw : cw;
  return {__builtin_convertvector(sine, vf), __builtin_convertvector(cosine, vf),
          __builtin_convertvector(2.0 * sine * cosine, vf),
          __builtin_convertvector((cosine - sine) * (cosine + sine), vf)};
}

// 32 entries of a table in two registers, picked per lane (an exact copy, on every path).
inline vf pick32(const float* table, vi k) {
#if defined(__AVX512F__)
  return reinterpret_cast<vf>(_mm512_maskz_permutex2var_ps(
      0xFFFF, reinterpret_cast<__m512>(loadf(table)), reinterpret_cast<__m512i>(k),
      reinterpret_cast<__m512>(loadf(table + kLanes))));
#else
  vf r;
  for (int l = 0; l < kLanes; ++l) r[l] = table[k[l] & (kZPieces - 1)];
  return r;
#endif
}

// One policy for all lanes; the lanes are episodes (block b of the columns).
struct ColumnLanes {
  const PolicyTables& p;
  const EpisodeColumns& e;
  int b;
  int S() const { return p.observation_size; }
  vf x(int t, int k) const {
    return loadf(e.obs + (std::size_t(t) * unsigned(S()) + unsigned(k)) * unsigned(e.lanes) +
                 unsigned(b) * kLanes);
  }
  vf a(int t, int i) const {
    return loadf(e.act + (std::size_t(t) * unsigned(p.action_size) + unsigned(i)) *
                             unsigned(e.lanes) +
                 unsigned(b) * kLanes);
  }
  vf wx(int i, int k) const { return splat(p.wx[i * S() + k]); }
  vf bias(int i) const { return splat(p.bias[i]); }
  vf invSigma(int i) const { return splat(p.inv_sigma[i]); }
  vf lsn(int i) const { return splat(p.lsn[i]); }
  vf harmonic(int i, int c) const { return splat(p.harmonic[i * kHarmonics + c]); }
  vf z(int i, int c, vi k) const { return pick32(p.zc + (i * kZCoefs + c) * kZPieces, k); }
  vi length() const {
    vi v;
    std::memcpy(&v, e.length + unsigned(b) * kLanes, sizeof v);
    return v;
  }
  vi outside() const {
    vi v;
    std::memcpy(&v, e.outside + unsigned(b) * kLanes, sizeof v);
    return v;
  }
};

// One episode for all lanes; the lanes are policies (their parameters packed side by side).
struct RowLanes {
  const EpisodeRow& e;
  const float* packed;  // per parameter, kLanes values: wx (J*S), bias, inv_sigma, lsn (J each)
                        // [, harmonic (J*kHarmonics), omega (2)] (is/batch_kernel.hpp)
  const float* packed_z;
  int S() const { return e.observation_size; }
  int J() const { return e.action_size; }
  vf x(int t, int k) const { return splat(e.obs[t * S() + k]); }
  vf a(int t, int i) const { return splat(e.act[t * J() + i]); }
  vf wx(int i, int k) const { return loadf(packed + (i * S() + k) * kLanes); }
  vf bias(int i) const { return loadf(packed + (J() * S() + i) * kLanes); }
  vf invSigma(int i) const { return loadf(packed + (J() * (S() + 1) + i) * kLanes); }
  vf lsn(int i) const { return loadf(packed + (J() * (S() + 2) + i) * kLanes); }
  vf harmonic(int i, int c) const {
    return loadf(packed + (rowHarmonics(S(), J()) + i * kHarmonics + c) * kLanes);
  }
  vd omega() const {
    const float* w = packed + rowOmega(S(), J()) * kLanes;
    return widen(loadf(w)) + widen(loadf(w + kLanes));
  }
  // zc of lane l's policy at piece k_l: packed_z[((i * kZCoefs + c) * kZPieces + k) * kLanes + l]
  vf z(int i, int c, vi k) const {
    const float* base = packed_z + (i * kZCoefs + c) * kZPieces * kLanes;
#if defined(__AVX512F__)
    const vi lane = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    const vi offset = (k & (kZPieces - 1)) * kLanes + lane;
    return reinterpret_cast<vf>(_mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xFFFF,
                                                        reinterpret_cast<__m512i>(offset), base, 4));
#else
    vf r;
    for (int l = 0; l < kLanes; ++l) r[l] = base[(k[l] & (kZPieces - 1)) * kLanes + l];
    return r;
#endif
  }
  vi length() const { return vi{} + e.steps; }
  vi outside() const { return vi{} + e.outside; }
};

// Action dimension i of decision t for one block of lanes: adds its quadratic term to q and
// multiplies its normaliser into keep.
template <bool Periodic, class Lanes>
inline void jointStep(const Lanes& src, int S, int J, int t, int i, const Phase& ph, vf& q,
                      vf& keep) {
      vf u = src.bias(i);
      int first = 0;
      if constexpr (Periodic) {  // the reference's order (policy/periodic_gaussian.cpp)
        u = u + src.harmonic(i, 0) * ph.s1;
        u = u + src.harmonic(i, 1) * ph.c1;
        u = u + src.harmonic(i, 2) * ph.s2;
        u = u + src.harmonic(i, 3) * ph.c2;
        first = J;  // the touch bits: the joint positions have no weight
      }
      (void)J;
      (void)ph;
      for (int k = first; k < S; ++k) u = u + src.wx(i, k) * src.x(t, k);
      const vf mu = 1.0f / (1.0f + expf16(-u));  // in [0, 1]
      const vf z = (src.a(t, i) - mu) * src.invSigma(i);
      q = q + (-0.5f * z * z - src.lsn(i));
      vi piece = __builtin_convertvector(mu * float(kZPieces), vi);
      piece = piece > kZPieces - 1 ? vi{} + (kZPieces - 1) : piece;
      const vf loc = mu * float(kZPieces) - __builtin_convertvector(piece, vf) - 0.5f;
      // degree 5 by Estrin's scheme (c0 highest): ((c0 l + c1) l^4 + (c2 l + c3) l^2) + c4 l + c5
      const vf l2 = loc * loc, l4 = l2 * l2;
      const vf z01 = src.z(i, 0, piece) * loc + src.z(i, 1, piece);
      const vf z23 = src.z(i, 2, piece) * loc + src.z(i, 3, piece);
      const vf z45 = src.z(i, 4, piece) * loc + src.z(i, 5, piece);
      keep = keep * ((z01 * l4 + z23 * l2) + z45);
}

// One block's log-likelihood so far: the double sum of its quadratic terms and the float
// product of its normalisers, logged into the sum when a fold is due.
struct Running {
  vd sum = splatd(0.0);
  vf prod = splat(1.0f);
};

// Whether the product is folded before the next decision (the same for every lane: Z >= 0.318,
// so kFoldFactors factors stay normal), counting its J factors in.
inline bool foldBefore(int& factors, int J) {
  const bool fold = factors + J > kFoldFactors;
  factors = fold ? J : factors + J;
  return fold;
}

// Decision t of one block of lanes.
template <bool Periodic, class Lanes>
inline void decide(const Lanes& src, int S, int J, int t, bool fold, const Phase& ph, Running& r) {
  if (fold) {
    r.sum = r.sum - logd16(widen(r.prod));
    r.prod = splat(1.0f);
  }
  vf q = splat(0.0f), keep = splat(1.0f);
  for (int i = 0; i < J; ++i) jointStep<Periodic>(src, S, J, t, i, ph, q, keep);
  // a lane past its episode's end adds 0 and multiplies by 1: the same bits as leaving it
  const vi on = t < src.length();
  r.sum = r.sum + widen(on ? q : splat(0.0f));
  r.prod = r.prod * (on ? keep : splat(1.0f));
}

// log Pr of the block's lanes into out (kLanes values).
template <class Lanes>
inline void finish(const Lanes& src, const Running& r, double* out) {
  vd v = r.sum - logd16(widen(r.prod));
  // an action outside [0, 1] (or NaN) has probability 0 under every policy of the class
  v = __builtin_convertvector(src.outside(), vl) != 0 ? splatd(-__builtin_inf()) : v;
  std::memcpy(out, &v, sizeof v);
}

// Decision-major over all blocks (for t, for each block), the blocks' sums and products kept in
// memory: consecutive iterations are independent, so the CPU overlaps their long dependency
// chains. Per lane the operations and their order are the rows', so the bits are the same (the
// periodic phase too: every lane computes it from the same two floats).
template <bool Periodic>
void columns(const PolicyTables& policy, const EpisodeColumns& episodes, double* out) {
  const int blocks = episodes.lanes / kLanes;
  const int S = policy.observation_size, J = policy.action_size;
  if (blocks == 0) return;
  Running* state = new Running[std::size_t(blocks)];
  int factors = 0;
  Phase ph{};
  for (int t = 0; t < episodes.steps; ++t) {
    const bool fold = foldBefore(factors, J);
    if constexpr (Periodic)
      ph = phaseAt(splatd(double(policy.omega[0])) + double(policy.omega[1]), t);
    for (int b = 0; b < blocks; ++b)
      decide<Periodic>(ColumnLanes{policy, episodes, b}, S, J, t, fold, ph, state[b]);
  }
  for (int b = 0; b < blocks; ++b) finish(ColumnLanes{policy, episodes, b}, state[b], out + b * kLanes);
  delete[] state;
}

template <bool Periodic>
void rows(const float* packed, int n, const EpisodeRow& episode, const float* phases,
          int phase_steps, double* out) {
  const int s = episode.observation_size, j = episode.action_size;
  const std::size_t per_lane = std::size_t(rowParameters(s, j, Periodic));
  const std::size_t block_floats = std::size_t(rowBlockFloats(s, j, Periodic));
  const int tabled = phases ? phase_steps : 0;
  double lane_out[kLanes];
  for (int first = 0, b = 0; first < n; first += kLanes, ++b) {
    const float* blk = packed + std::size_t(b) * block_floats;
    const RowLanes src{episode, blk, blk + per_lane * kLanes};
    const float* tab =
        tabled ? phases + std::size_t(b) * std::size_t(rowPhaseFloats(tabled)) : nullptr;
    Running r;
    int factors = 0;
    Phase ph{};
    for (int t = 0; t < episode.steps; ++t) {
      if constexpr (Periodic) {
        if (t < tabled) {
          const float* at = tab + std::size_t(t) * kHarmonics * kLanes;
          ph = {loadf(at), loadf(at + kLanes), loadf(at + 2 * kLanes), loadf(at + 3 * kLanes)};
        } else {
          ph = phaseAt(src.omega(), t);
        }
      }
      decide<Periodic>(src, s, j, t, foldBefore(factors, j), ph, r);
    }
    finish(src, r, lane_out);
    for (int l = 0; l < kLanes && first + l < n; ++l) out[first + l] = lane_out[l];
  }
}

}  // namespace

void CRAWLER_KERNEL_CAT(column, CRAWLER_KERNEL_SUFFIX)(const PolicyTables& policy,
                                                       const EpisodeColumns& episodes,
                                                       double* out) {
  if (policy.harmonic)
    columns<true>(policy, episodes, out);
  else
    columns<false>(policy, episodes, out);
}

void CRAWLER_KERNEL_CAT(row, CRAWLER_KERNEL_SUFFIX)(const float* packed, int n,
                                                    const EpisodeRow& episode, bool periodic,
                                                    const float* phases, int phase_steps,
                                                    double* out) {
  if (periodic)
    rows<true>(packed, n, episode, phases, phase_steps, out);
  else
    rows<false>(packed, n, episode, phases, phase_steps, out);
}

void CRAWLER_KERNEL_CAT(rowPhases, CRAWLER_KERNEL_SUFFIX)(const float* block, int s, int j,
                                                          int steps, float* out) {
  const EpisodeRow none{s, j, 0, nullptr, nullptr, 0};
  const RowLanes src{none, block, nullptr};
  for (int t = 0; t < steps; ++t) {  // the rows' own phaseAt on the same omega: the same bits
    const Phase ph = phaseAt(src.omega(), t);
    float* at = out + std::size_t(t) * kHarmonics * kLanes;
    std::memcpy(at, &ph.s1, sizeof ph.s1);
    std::memcpy(at + kLanes, &ph.c1, sizeof ph.c1);
    std::memcpy(at + 2 * kLanes, &ph.s2, sizeof ph.s2);
    std::memcpy(at + 3 * kLanes, &ph.c2, sizeof ph.c2);
  }
}

}  // namespace crawler::is::kernel
