#include "crawler/is/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

namespace crawler::is {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

void requireSameSize(Eigen::Index a, Eigen::Index b, const char* where) {
  if (a != b) throw std::invalid_argument(std::string(where) + ": sizes differ");
}

// Weights below e^kWeightFloor (3.3e-308, a few times the smallest normal double) are 0.
constexpr double kWeightFloor = -708.0;

// w_i = exp(log_w_i - m) for a maximum m of log_w, with the bits of the plain form
// (log_w.array() - m).exp(), except that a weight below e^kWeightFloor is 0. Eigen's exp clamps
// its argument at -709.78 and returns a subnormal there (never 0 for a finite argument), and
// arithmetic on subnormals is about ten times slower; with a fine class an archive's log weights
// spread over thousands of nats, and most weights are that small. Beside the largest weight, 1,
// such a weight changes neither sum w nor sum w^2, and sum R w only if that sum is itself below
// about K |R| 1e-308. So only the entries at or above the floor go through the exp: the plain
// form evaluates packets of kPacket entries with Eigen's vectorised exp, whose lanes do not
// depend on each other, and the last n % kPacket entries with std::exp (Eigen's scalar path);
// here the packet entries that are kept are packed together and given to the same vectorised
// exp, and the tail to std::exp. NaN stays NaN. (Tested against the plain form.)
constexpr Eigen::Index kPacket = Eigen::internal::packet_traits<double>::size;

Eigen::ArrayXd weightsBelowMax(const Eigen::Ref<const Eigen::VectorXd>& log_w, double m) {
  const Eigen::Index n = log_w.size(), packed_end = n - n % kPacket;
  const auto kept = [](double x) { return !(x < kWeightFloor); };  // NaN too
  Eigen::ArrayXd w = Eigen::ArrayXd::Zero(n);
  std::vector<Eigen::Index> at;
  Eigen::ArrayXd args(packed_end + kPacket);
  for (Eigen::Index i = 0; i < packed_end; ++i) {
    const double x = log_w(i) - m;
    if (!kept(x)) continue;
    args(Eigen::Index(at.size())) = x;
    at.push_back(i);
  }
  const auto count = Eigen::Index(at.size());
  const Eigen::Index whole = (count + kPacket - 1) / kPacket * kPacket;
  args.segment(count, whole - count).setZero();
  const Eigen::ArrayXd e = args.head(whole).exp();  // whole packets: Eigen's vectorised exp
  for (Eigen::Index k = 0; k < count; ++k) w(at[std::size_t(k)]) = e(k);
  for (Eigen::Index i = packed_end; i < n; ++i) {
    const double x = log_w(i) - m;
    if (kept(x)) w(i) = std::exp(x);
  }
  return w;
}

}  // namespace

double logSumExp(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() == 0) return kNegInf;
  const double m = v.maxCoeff();
  if (m == kNegInf) return kNegInf;
  if (m == std::numeric_limits<double>::infinity()) return m;
  return m + std::log((v.array() - m).exp().sum());
}

double effectiveSampleSize(const Eigen::Ref<const Eigen::VectorXd>& log_w) {
  if (log_w.size() == 0) return 0.0;
  const double m = log_w.maxCoeff();
  if (!std::isfinite(m)) return 0.0;
  const Eigen::ArrayXd w = weightsBelowMax(log_w, m);
  return w.sum() * w.sum() / w.square().sum();
}

Estimate ordinaryIs(const Eigen::VectorXd& log_w, const Eigen::VectorXd& returns) {
  requireSameSize(log_w.size(), returns.size(), "ordinaryIs");
  Estimate e;
  e.samples = static_cast<int>(log_w.size());
  if (log_w.size() == 0) return e;
  e.ess = effectiveSampleSize(log_w);
  const double m = log_w.maxCoeff();
  if (m == kNegInf) {
    e.value = 0.0;
    return e;
  }
  const double s = (returns.array() * (log_w.array() - m).exp()).sum();
  if (s == 0.0) {
    e.value = 0.0;
    return e;
  }
  e.value = std::copysign(std::exp(std::log(std::abs(s)) + m - std::log(double(log_w.size()))), s);
  return e;
}

Estimate weightedIs(const Eigen::VectorXd& log_w, const Eigen::VectorXd& returns) {
  requireSameSize(log_w.size(), returns.size(), "weightedIs");
  Estimate e;
  e.samples = static_cast<int>(log_w.size());
  if (log_w.size() == 0) return e;
  const double m = log_w.maxCoeff();
  if (!std::isfinite(m)) return e;  // no usable weight: value undefined (NaN)
  const Eigen::ArrayXd w = weightsBelowMax(log_w, m);
  const double sw = w.sum();
  e.value = (returns.array() * w).sum() / sw;
  e.ess = sw * sw / w.square().sum();
  return e;
}

Estimate temperedWeightedIs(const Eigen::VectorXd& log_w, const Eigen::VectorXd& returns,
                            double ess_target, double* alpha_out) {
  requireSameSize(log_w.size(), returns.size(), "temperedWeightedIs");
  if (alpha_out) *alpha_out = 1.0;
  Estimate plain = weightedIs(log_w, returns);
  if (!(ess_target > 0.0) || !std::isfinite(plain.value)) return plain;
  const double nonzero = double((log_w.array() > kNegInf).count());
  const double target = std::min(ess_target, nonzero);
  if (plain.ess >= target) return plain;
  // alpha scales the finite log weights only: a zero weight stays zero at every alpha
  const auto usable = log_w.array() > kNegInf;
  auto tempered = [&](double alpha) -> Eigen::VectorXd {
    return usable.select(alpha * log_w.array(), kNegInf).matrix();
  };
  // Each halving asks whether effectiveSampleSize(tempered(mid)) >= target. Most answers are
  // clear from the few largest weights: with the log weights sorted once, a halving adds
  // w = exp(alpha l - alpha l_max) from the largest down (std::exp) and stops as soon as the
  // answer is known. A weight no larger than all before it can only raise the ESS, so the ESS
  // of the weights so far bounds it from below; the later weights are at most the last one, so
  // (s1 + n w)^2 / s2 bounds it from above (n of them left). Weights more than kNearNats below
  // the largest are left out (they add at most K e^-40 beside the largest weight, 1). These
  // sums are within about 4 K 2^-53 of the full form's, relative (exp and sums of K terms
  // round at about K 2^-53), so an answer is taken only when it is clear by 64 K 2^-53;
  // otherwise, as the halvings close in on the target, the full form is computed (about 5 of
  // the 50 halvings in BM_ArchiveFine). Every answer, and with it alpha's bits, is the full
  // form's (tested against the plain bisection).
  constexpr double kNearNats = 40.0;
  std::vector<double> sorted;
  for (Eigen::Index i = 0; i < log_w.size(); ++i)
    if (usable(i)) sorted.push_back(log_w(i));
  std::sort(sorted.begin(), sorted.end(), std::greater<double>());
  const double clear =
      64.0 * double(sorted.size()) * std::numeric_limits<double>::epsilon() / 2.0;
  const double above = target * (1.0 + clear), below = target * (1.0 - clear);
  const auto reaches = [&](double alpha) {
    // the full form's log weights are alpha * log_w and its maximum alpha * l_max, rounded the
    // same way (alpha > 0: the rounded product is monotone in l)
    const double top = alpha * sorted.front();
    const std::size_t n = sorted.size();
    double s1 = 0.0, s2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = alpha * sorted[k] - top;
      if (d < -kNearNats) break;
      const double w = std::exp(d);
      s1 += w;
      s2 += w * w;
      if (s1 * s1 >= above * s2) return true;
      const double high = s1 + double(n - 1 - k) * w;
      if (high * high < below * s2) return false;
    }
    if (s1 * s1 >= above * s2) return true;
    if (s1 * s1 < below * s2) return false;
    return effectiveSampleSize(tempered(alpha)) >= target;
  };
  double lo = 0.0, hi = 1.0;  // ESS at lo >= target > ESS at hi
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? lo : hi) = mid;
  }
  if (alpha_out) *alpha_out = lo;
  return weightedIs(tempered(lo), returns);
}

Estimate sheltonIs(const Eigen::VectorXd& log_target, const Eigen::VectorXd& log_mixture,
                   const Eigen::VectorXd& returns, double ess_target) {
  requireSameSize(log_target.size(), log_mixture.size(), "sheltonIs");
  if (ess_target > 0.0) return temperedWeightedIs(log_target - log_mixture, returns, ess_target);
  return weightedIs(log_target - log_mixture, returns);
}

Estimate perDecisionOrdinary(const std::vector<Eigen::VectorXd>& log_ratio_prefix,
                             const std::vector<Eigen::VectorXd>& rewards) {
  requireSameSize(Eigen::Index(log_ratio_prefix.size()), Eigen::Index(rewards.size()),
                  "perDecisionOrdinary");
  Estimate e;
  const std::size_t n = rewards.size();
  e.samples = static_cast<int>(n);
  if (n == 0) return e;
  double total = 0.0;
  std::size_t max_len = 0;
  for (std::size_t i = 0; i < n; ++i) {
    requireSameSize(log_ratio_prefix[i].size(), rewards[i].size(), "perDecisionOrdinary");
    const Eigen::Index m = rewards[i].size();
    if (m == 0) continue;
    max_len = std::max(max_len, std::size_t(m));
    total += (rewards[i].array() * log_ratio_prefix[i].array().exp()).sum() / double(m);
  }
  e.value = total / double(n);
  double ess = 0.0;
  int counted = 0;
  for (std::size_t t = 0; t < max_len; ++t) {
    std::vector<double> lw;
    for (std::size_t i = 0; i < n; ++i)
      if (std::size_t(rewards[i].size()) > t) lw.push_back(log_ratio_prefix[i](Eigen::Index(t)));
    ess +=
        effectiveSampleSize(Eigen::Map<const Eigen::VectorXd>(lw.data(), Eigen::Index(lw.size())));
    ++counted;
  }
  e.ess = counted ? ess / counted : 0.0;
  return e;
}

Estimate perDecisionWeighted(const std::vector<Eigen::VectorXd>& log_ratio_prefix,
                             const std::vector<Eigen::VectorXd>& rewards) {
  requireSameSize(Eigen::Index(log_ratio_prefix.size()), Eigen::Index(rewards.size()),
                  "perDecisionWeighted");
  Estimate e;
  const std::size_t n = rewards.size();
  e.samples = static_cast<int>(n);
  std::size_t max_len = 0;
  for (std::size_t i = 0; i < n; ++i) {
    requireSameSize(log_ratio_prefix[i].size(), rewards[i].size(), "perDecisionWeighted");
    max_len = std::max(max_len, std::size_t(rewards[i].size()));
  }
  if (max_len == 0) return e;
  double value = 0.0, ess = 0.0;
  int counted = 0;
  for (std::size_t t = 0; t < max_len; ++t) {
    std::vector<double> lw, r;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::size_t(rewards[i].size()) <= t) continue;
      lw.push_back(log_ratio_prefix[i](Eigen::Index(t)));
      r.push_back(rewards[i](Eigen::Index(t)));
    }
    const Eigen::Map<const Eigen::VectorXd> lwv(lw.data(), Eigen::Index(lw.size()));
    const Eigen::Map<const Eigen::VectorXd> rv(r.data(), Eigen::Index(r.size()));
    const Estimate et = weightedIs(lwv, rv);
    if (std::isnan(et.value)) continue;
    value += et.value;
    ess += et.ess;
    ++counted;
  }
  if (counted == 0) return e;
  e.value = value / counted;
  e.ess = ess / counted;
  return e;
}

Eigen::VectorXd prefixLogRatios(const Eigen::VectorXd& target_step_logp,
                                const Eigen::VectorXd& behaviour_step_logp) {
  requireSameSize(target_step_logp.size(), behaviour_step_logp.size(), "prefixLogRatios");
  Eigen::VectorXd out(target_step_logp.size());
  double acc = 0.0;
  for (Eigen::Index t = 0; t < out.size(); ++t) {
    acc += target_step_logp(t) - behaviour_step_logp(t);
    out(t) = acc;
  }
  return out;
}

Eigen::VectorXd mixturePrefixLogRatios(const Eigen::VectorXd& target_step_logp,
                                       const std::vector<Eigen::VectorXd>& behaviour_step_logp) {
  const Eigen::Index m = target_step_logp.size();
  const Eigen::Index n = Eigen::Index(behaviour_step_logp.size());
  Eigen::VectorXd acc_b = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd out(m);
  double acc_t = 0.0;
  for (Eigen::Index t = 0; t < m; ++t) {
    acc_t += target_step_logp(t);
    for (Eigen::Index j = 0; j < n; ++j) {
      requireSameSize(behaviour_step_logp[std::size_t(j)].size(), m, "mixturePrefixLogRatios");
      acc_b(j) += behaviour_step_logp[std::size_t(j)](t);
    }
    out(t) = acc_t - logSumExp(acc_b);
  }
  return out;
}

}  // namespace crawler::is
