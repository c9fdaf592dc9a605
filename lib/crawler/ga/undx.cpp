#include "crawler/ga/undx.hpp"

#include <cmath>
#include <stdexcept>

namespace crawler::ga {

void UndxConfig::validate() const {
  if (!(alpha >= 0.0 && std::isfinite(alpha)))
    throw std::invalid_argument("UndxConfig.alpha must be finite and >= 0");
  if (!(beta >= 0.0 && std::isfinite(beta)))
    throw std::invalid_argument("UndxConfig.beta must be finite and >= 0");
}

Eigen::VectorXd undx(const Eigen::VectorXd& p1, const Eigen::VectorXd& p2,
                     const Eigen::VectorXd& p3, const UndxConfig& config, core::Rng& rng) {
  const Eigen::Index n = p1.size();
  if (n < 1 || p2.size() != n || p3.size() != n)
    throw std::invalid_argument("undx: parents must have one non-zero size");
  const Eigen::VectorXd m = 0.5 * (p1 + p2);
  const Eigen::VectorXd d = p2 - p1;
  const double dn = d.norm();
  const bool degenerate = !(dn > 1e-300);
  double dist;  // D
  Eigen::VectorXd e1;
  if (degenerate) {
    dist = (p3 - m).norm();
  } else {
    e1 = d / dn;
    const Eigen::VectorXd r = p3 - p1;
    dist = (r - r.dot(e1) * e1).norm();
  }
  const double sd_cross = config.beta * dist / std::sqrt(static_cast<double>(n));
  Eigen::VectorXd t(n);
  for (Eigen::Index k = 0; k < n; ++k) t(k) = sd_cross * core::standardNormal(rng);
  if (degenerate) return m + t;
  t -= t.dot(e1) * e1;
  const double z = config.alpha * dn * core::standardNormal(rng);
  return m + t + z * e1;
}

std::vector<Eigen::VectorXd> undxChildren(const Eigen::VectorXd& p1, const Eigen::VectorXd& p2,
                                          const Eigen::VectorXd& p3, int count,
                                          const UndxConfig& config, core::Rng& rng) {
  std::vector<Eigen::VectorXd> out;
  out.reserve(std::size_t(std::max(count, 0)));
  for (int c = 0; c < count; ++c) out.push_back(undx(p1, p2, p3, config, rng));
  return out;
}

}  // namespace crawler::ga
