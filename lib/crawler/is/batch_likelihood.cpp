#include "crawler/is/batch_likelihood.hpp"

#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "crawler/policy/periodic_gaussian.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/policy/truncated_normal.hpp"

namespace crawler::is {

namespace {

using kernel::kZCoefs;
using kernel::kZPieces;

// The 6 Chebyshev nodes on [-1/2, 1/2] (0.5 cos((2j + 1) pi / 12)), as literals so that the
// tables do not depend on the C library's cos.
constexpr std::array<double, kZCoefs> kNodes = {
    0.48296291314453416,  0.3535533905932738,  0.12940952255126037,
    -0.12940952255126037, -0.3535533905932738, -0.48296291314453416};

// The inverse of the Vandermonde matrix V(j, d) = node_j^(5 - d), by Gauss-Jordan elimination
// with partial pivoting: coefficients (highest degree first) = inverse * values.
std::array<std::array<double, kZCoefs>, kZCoefs> inverseVandermonde() {
  constexpr int n = kZCoefs;
  std::array<std::array<double, 2 * n>, n> m{};
  for (int j = 0; j < n; ++j) {
    for (int d = 0; d < n; ++d) m[j][d] = std::pow(kNodes[std::size_t(j)], n - 1 - d);
    m[j][std::size_t(n + j)] = 1.0;
  }
  for (int c = 0; c < n; ++c) {
    int pivot = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
    std::swap(m[c], m[pivot]);
    const double d = m[c][c];
    for (auto& v : m[c]) v /= d;
    for (int r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = m[r][c];
      for (int k = 0; k < 2 * n; ++k) m[r][k] -= f * m[c][k];
    }
  }
  std::array<std::array<double, n>, n> inv{};
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < n; ++k) inv[r][k] = m[r][n + k];
  return inv;
}

const std::array<std::array<double, kZCoefs>, kZCoefs>& vandermondeInverse() {
  static const auto inv = inverseVandermonde();
  return inv;
}

std::atomic<int> g_path{int(KernelPath::automatic)};

KernelPath pathInUse() {
  const auto p = KernelPath(g_path.load(std::memory_order_relaxed));
  if (p != KernelPath::automatic) return p;
  if (kernelPathAvailable(KernelPath::avx512)) return KernelPath::avx512;
  return KernelPath::generic;
}

void runColumn(const kernel::PolicyTables& p, const kernel::EpisodeColumns& e, double* out) {
  switch (pathInUse()) {
    case KernelPath::avx512: return kernel::columnAvx512(p, e, out);
    default: return kernel::columnGeneric(p, e, out);
  }
}

void runRow(const float* packed, int n, const kernel::EpisodeRow& e, bool periodic,
            const float* phases, int phase_steps, double* out) {
  switch (pathInUse()) {
    case KernelPath::avx512:
      return kernel::rowAvx512(packed, n, e, periodic, phases, phase_steps, out);
    default: return kernel::rowGeneric(packed, n, e, periodic, phases, phase_steps, out);
  }
}

void runRowPhases(const float* block, int s, int j, int steps, float* out) {
  switch (pathInUse()) {
    case KernelPath::avx512: return kernel::rowPhasesAvx512(block, s, j, steps, out);
    default: return kernel::rowPhasesGeneric(block, s, j, steps, out);
  }
}

// n rounded up to whole blocks of kLanes.
int roundUp(int n) { return (n + kernel::kLanes - 1) / kernel::kLanes * kernel::kLanes; }

std::string shapeText(const policy::PolicyShape& s) {
  return std::string(s.policy_class->name()) + " with " + std::to_string(s.action_size) +
         " action dimensions";
}

}  // namespace

bool kernelPathAvailable(KernelPath path) {
  switch (path) {
    case KernelPath::automatic:
    case KernelPath::generic: return true;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    case KernelPath::avx512: {
      static const bool has = __builtin_cpu_supports("avx512f");
      return has;
    }
#endif
    default: return false;
  }
}

void setKernelPath(KernelPath path) {
  if (!kernelPathAvailable(path))
    throw std::invalid_argument("batch kernel: this CPU has no AVX-512");
  g_path.store(int(path), std::memory_order_relaxed);
}

const char* kernelPathName() {
  switch (pathInUse()) {
    case KernelPath::avx512: return "avx512";
    default: return "generic";
  }
}

bool batchKernelSupports(const policy::PolicyShape& shape) {
  return (shape.policy_class == &policy::sigmoidGaussianClass() ||
          policy::isPeriodicGaussian(*shape.policy_class)) &&
         shape.action_size >= 1 && shape.action_size <= kernel::kMaxJoints &&
         shape.observation_size >= 1;
}

BatchPolicy::BatchPolicy(const policy::Policy& p) {
  const auto* sg = dynamic_cast<const policy::SigmoidGaussianPolicy*>(&p);
  const auto* pg = dynamic_cast<const policy::PeriodicGaussianPolicy*>(&p);
  if ((!sg && !pg) || !batchKernelSupports(p.shape()))
    throw std::invalid_argument("batch kernel: no batch form for " + shapeText(p.shape()));
  const int s = p.shape().observation_size, j = p.shape().action_size;
  const std::size_t zsize = std::size_t(j) * kZCoefs * kZPieces;
  const std::size_t periodic_size = pg ? std::size_t(j) * kernel::kHarmonics + 2 : 0;
  data_.assign(std::size_t(j) * std::size_t(s + 3) + zsize + periodic_size, 0.0f);
  float* wx = data_.data();
  float* bias = wx + j * s;
  float* inv_sigma = bias + j;
  float* lsn = inv_sigma + j;
  float* zc = lsn + j;
  float* harmonic = pg ? zc + zsize : nullptr;
  float* omega = pg ? harmonic + j * kernel::kHarmonics : nullptr;
  const Eigen::VectorXd& theta = p.parameters();
  if (sg) {
    // the same split as SigmoidGaussianPolicy's: u = (w(0:S) - w(S:2S)) . x + sum w(S:2S)
    for (int i = 0; i < j; ++i) {
      double b = 0.0;
      for (int k = 0; k < s; ++k) {
        const double w_on = theta(policy::SigmoidGaussianPolicy::meanWeightIndex(s, k, i));
        const double w_off = theta(policy::SigmoidGaussianPolicy::meanWeightIndex(s, s + k, i));
        wx[i * s + k] = float(w_on - w_off);
        b += w_off;
      }
      bias[i] = float(b);
    }
  } else {
    // PeriodicGaussianPolicy's block i: (b, a1, c1, a2, c2, s, f_1..f_T); the joint positions
    // (the first J inputs) have no weight, the touch bits have f
    const int block = policy::PeriodicGaussianPolicy::kTermsPerJoint + (s - j);
    for (int i = 0; i < j; ++i) {
      const double* q = theta.data() + static_cast<Eigen::Index>(i) * block;
      bias[i] = float(q[0]);
      for (int c = 0; c < kernel::kHarmonics; ++c)
        harmonic[i * kernel::kHarmonics + c] = float(q[1 + c]);
      for (int k = j; k < s; ++k)
        wx[i * s + k] = float(q[policy::PeriodicGaussianPolicy::kTermsPerJoint + (k - j)]);
    }
    const double w = pg->frequency();
    omega[0] = float(w);
    omega[1] = float(w - double(omega[0]));
  }
  const Eigen::VectorXd& sigmas = sg ? sg->stddev() : pg->stddev();
  const auto& inv = vandermondeInverse();
  for (int i = 0; i < j; ++i) {
    const double sigma = sigmas(i);
    const double is = 1.0 / sigma;
    inv_sigma[i] = float(is);
    lsn[i] = float(std::log(sigma) + policy::kLogSqrt2Pi);
    // Z(mu) = Z(1 - mu): the upper half of the pieces mirrors the lower (piece 31 - p at local
    // coordinate -l), so half the normalisers are computed and the odd powers change sign
    for (int piece = 0; piece < kZPieces / 2; ++piece) {
      std::array<double, kZCoefs> z{};
      for (int n = 0; n < kZCoefs; ++n)
        z[std::size_t(n)] =
            policy::truncMassInside((piece + 0.5 + kNodes[std::size_t(n)]) / kZPieces, is);
      for (int c = 0; c < kZCoefs; ++c) {
        double v = 0.0;
        for (int n = 0; n < kZCoefs; ++n) v += inv[std::size_t(c)][std::size_t(n)] * z[std::size_t(n)];
        const float f = float(v);
        const bool odd = (kZCoefs - 1 - c) % 2 == 1;  // coefficient c multiplies l^(5 - c)
        zc[(i * kZCoefs + c) * kZPieces + piece] = f;
        zc[(i * kZCoefs + c) * kZPieces + (kZPieces - 1 - piece)] = odd ? -f : f;
      }
    }
  }
  tables_ = {s, j, wx, bias, inv_sigma, lsn, zc, harmonic, omega};
}

EpisodeColumnStore::EpisodeColumnStore(int observation_size, int action_size)
    : s_(observation_size), j_(action_size) {
  view_.observation_size = s_;
  view_.action_size = j_;
}

void EpisodeColumnStore::clear() {
  slots_ = 0;
  obs_.clear();
  act_.clear();
  length_.clear();
  outside_.clear();
  view_ = kernel::EpisodeColumns{};
  view_.observation_size = s_;
  view_.action_size = j_;
}

void EpisodeColumnStore::reshape(int lanes, int steps) {
  if (lanes <= view_.lanes && steps <= view_.steps) return;
  lanes = std::max(lanes, view_.lanes);
  steps = std::max(steps, view_.steps);
  std::vector<float> obs(std::size_t(steps) * std::size_t(s_) * std::size_t(lanes), 0.0f);
  std::vector<float> act(std::size_t(steps) * std::size_t(j_) * std::size_t(lanes), 0.0f);
  for (int t = 0; t < view_.steps; ++t) {
    for (int k = 0; k < s_; ++k)
      std::copy_n(obs_.begin() + std::ptrdiff_t((t * s_ + k) * view_.lanes), view_.lanes,
                  obs.begin() + std::ptrdiff_t((t * s_ + k) * lanes));
    for (int i = 0; i < j_; ++i)
      std::copy_n(act_.begin() + std::ptrdiff_t((t * j_ + i) * view_.lanes), view_.lanes,
                  act.begin() + std::ptrdiff_t((t * j_ + i) * lanes));
  }
  obs_.swap(obs);
  act_.swap(act);
  length_.resize(std::size_t(lanes), 0);
  outside_.resize(std::size_t(lanes), 0);
  view_.lanes = lanes;
  view_.steps = steps;
  view_.obs = obs_.data();
  view_.act = act_.data();
  view_.length = length_.data();
  view_.outside = outside_.data();
}

namespace {
// Whether an action of the first m decisions is outside [0, 1] (or NaN).
int anyOutside(const core::Episode& h, int m) {
  for (int t = 0; t < m; ++t)
    for (Eigen::Index i = 0; i < h.actions.rows(); ++i)
      if (!(h.actions(i, t) >= 0.0 && h.actions(i, t) <= 1.0)) return 1;
  return 0;
}
}  // namespace

void EpisodeColumnStore::set(int slot, const core::Episode& h) {
  const int m = h.length();
  if (slot < 0 || h.observations.rows() != s_ || h.actions.rows() != j_ ||
      h.observations.cols() < m || h.actions.cols() < m)
    throw std::invalid_argument("batch kernel: episode does not match the policy's shape");
  if (slot >= view_.lanes || m > view_.steps)
    reshape(slot >= view_.lanes ? roundUp(std::max(slot + 1, 2 * view_.lanes)) : view_.lanes,
            std::max(m, view_.steps));
  const auto lanes = std::size_t(view_.lanes);
  for (int t = 0; t < view_.steps; ++t) {
    for (int k = 0; k < s_; ++k)
      obs_[std::size_t(t * s_ + k) * lanes + std::size_t(slot)] =
          t < m ? float(h.observations(k, t)) : 0.0f;
    for (int i = 0; i < j_; ++i)
      act_[std::size_t(t * j_ + i) * lanes + std::size_t(slot)] =
          t < m ? float(h.actions(i, t)) : 0.0f;
  }
  length_[std::size_t(slot)] = m;
  outside_[std::size_t(slot)] = anyOutside(h, m);
  slots_ = std::max(slots_, slot + 1);
}

Eigen::VectorXd batchLogLikelihoods(const BatchPolicy& policy, const EpisodeColumnStore& store) {
  const kernel::EpisodeColumns& v = store.view();
  if (policy.tables().observation_size != v.observation_size ||
      policy.tables().action_size != v.action_size)
    throw std::invalid_argument("batch kernel: the episodes do not match the policy's shape");
  Eigen::VectorXd all(v.lanes);
  if (v.lanes > 0) {
    runColumn(policy.tables(), v, all.data());
  }
  return all.head(store.slots());
}

namespace {
struct RowData {
  std::vector<float> obs, act;
  kernel::EpisodeRow row;
};
RowData rowOf(const core::Episode& h, int s, int j) {
  const int m = h.length();
  if (h.observations.rows() != s || h.actions.rows() != j || h.observations.cols() < m ||
      h.actions.cols() < m)
    throw std::invalid_argument("batch kernel: episode does not match the policy's shape");
  RowData d;
  d.obs.resize(std::size_t(m) * std::size_t(s));
  d.act.resize(std::size_t(m) * std::size_t(j));
  for (int t = 0; t < m; ++t) {
    for (int k = 0; k < s; ++k) d.obs[std::size_t(t * s + k)] = float(h.observations(k, t));
    for (int i = 0; i < j; ++i) d.act[std::size_t(t * j + i)] = float(h.actions(i, t));
  }
  d.row = {s, j, m, d.obs.data(), d.act.data(), anyOutside(h, m)};
  return d;
}
}  // namespace

PolicyRowStore::PolicyRowStore(int observation_size, int action_size)
    : s_(observation_size), j_(action_size) {}

void PolicyRowStore::clear() {
  slots_ = 0;
  periodic_ = false;
  phase_steps_ = 0;
  packed_.clear();
  phases_.clear();
}

void PolicyRowStore::computePhases(std::size_t block) {
  const auto floats = std::size_t(kernel::rowPhaseFloats(phase_steps_));
  if (phases_.size() < (block + 1) * floats) phases_.resize((block + 1) * floats, 0.0f);
  runRowPhases(packed_.data() + block * std::size_t(kernel::rowBlockFloats(s_, j_, true)), s_, j_,
               phase_steps_, phases_.data() + block * floats);
}

void PolicyRowStore::setPhaseSteps(int steps) {
  if (steps < 0) throw std::invalid_argument("batch kernel: negative phase steps");
  phase_steps_ = steps;
  phases_.clear();
  if (!periodic_ || steps == 0) return;
  const int blocks = (slots_ + kernel::kLanes - 1) / kernel::kLanes;
  for (int b = 0; b < blocks; ++b) computePhases(std::size_t(b));
}

void PolicyRowStore::set(int slot, const BatchPolicy& policy) {
  const kernel::PolicyTables& p = policy.tables();
  const bool periodic = p.harmonic != nullptr;
  if (slot < 0 || p.observation_size != s_ || p.action_size != j_ ||
      (slots_ > 0 && periodic != periodic_))
    throw std::invalid_argument("batch kernel: policy does not match the store's shape");
  periodic_ = periodic;
  // the layout of kernel::rowGeneric (is/batch_kernel.hpp)
  const std::size_t per_lane = std::size_t(kernel::rowParameters(s_, j_, periodic));
  const std::size_t zcount = std::size_t(j_) * kZCoefs * kZPieces;
  const std::size_t block_floats = std::size_t(kernel::rowBlockFloats(s_, j_, periodic));
  const auto block = std::size_t(slot / kernel::kLanes), lane = std::size_t(slot % kernel::kLanes);
  if (packed_.size() < (block + 1) * block_floats)
    packed_.resize(std::max((block + 1) * block_floats, 2 * packed_.size()), 0.0f);
  float* b = packed_.data() + block * block_floats;
  const auto put = [&](std::size_t index, float v) { b[index * kernel::kLanes + lane] = v; };
  const int s = s_, j = j_;
  for (int i = 0; i < j; ++i) {
    for (int k = 0; k < s; ++k) put(std::size_t(i * s + k), p.wx[i * s + k]);
    put(std::size_t(j * s + i), p.bias[i]);
    put(std::size_t(j * (s + 1) + i), p.inv_sigma[i]);
    put(std::size_t(j * (s + 2) + i), p.lsn[i]);
  }
  if (periodic) {
    const auto h = std::size_t(kernel::rowHarmonics(s, j)), w = std::size_t(kernel::rowOmega(s, j));
    for (std::size_t c = 0; c < std::size_t(j) * kernel::kHarmonics; ++c) put(h + c, p.harmonic[c]);
    put(w, p.omega[0]);
    put(w + 1, p.omega[1]);
  }
  for (std::size_t z = 0; z < zcount; ++z) put(per_lane + z, p.zc[z]);
  slots_ = std::max(slots_, slot + 1);
  if (periodic && phase_steps_ > 0) computePhases(block);
}

Eigen::VectorXd batchLogLikelihoods(const PolicyRowStore& store, const core::Episode& episode) {
  Eigen::VectorXd out(store.slots());
  if (store.slots() == 0) return out;
  const RowData d = rowOf(episode, store.observationSize(), store.actionSize());
  runRow(store.data(), store.slots(), d.row, store.periodic(), store.phases(), store.phaseSteps(),
         out.data());
  return out;
}

Eigen::VectorXd batchLogLikelihoods(const std::vector<const BatchPolicy*>& policies,
                                    const core::Episode& episode) {
  if (policies.empty()) return Eigen::VectorXd(0);
  PolicyRowStore store(policies.front()->tables().observation_size,
                       policies.front()->tables().action_size);
  for (std::size_t j = policies.size(); j-- > 0;) store.set(int(j), *policies[j]);  // sized once
  return batchLogLikelihoods(store, episode);
}

double batchLogLikelihood(const BatchPolicy& policy, const core::Episode& episode) {
  return batchLogLikelihoods(std::vector<const BatchPolicy*>{&policy}, episode)(0);
}

}  // namespace crawler::is
