#include "crawler/is/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crawler::is {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

void requireSameSize(Eigen::Index a, Eigen::Index b, const char* where) {
  if (a != b) throw std::invalid_argument(std::string(where) + ": sizes differ");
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
  const Eigen::ArrayXd w = (log_w.array() - m).exp();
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
  const Eigen::ArrayXd w = (log_w.array() - m).exp();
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
  double lo = 0.0, hi = 1.0;  // ESS at lo >= target > ESS at hi
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (effectiveSampleSize(tempered(mid)) >= target ? lo : hi) = mid;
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
