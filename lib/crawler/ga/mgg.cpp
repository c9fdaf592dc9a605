#include "crawler/ga/mgg.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace crawler::ga {

std::array<int, 3> pickParents(int n, core::Rng& rng) {
  if (n < 3) throw std::invalid_argument("pickParents: need a population of at least 3");
  const auto un = static_cast<std::uint64_t>(n);
  const int a = static_cast<int>(core::uniformIndex(rng, un));
  int b = static_cast<int>(core::uniformIndex(rng, un - 1));
  if (b >= a) ++b;
  int lo = std::min(a, b), hi = std::max(a, b);
  int c = static_cast<int>(core::uniformIndex(rng, un - 2));
  if (c >= lo) ++c;
  if (c >= hi) ++c;
  return {a, b, c};
}

int roulette(const std::vector<double>& weights, core::Rng& rng) {
  double total = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("roulette: weights must be finite and >= 0");
    total += w;
  }
  if (!(total > 0.0)) throw std::invalid_argument("roulette: weights sum to zero");
  const double u = core::uniform01(rng) * total;
  double acc = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    acc += weights[i];
    if (u < acc) return static_cast<int>(i);
  }
  // rounding: the last positive weight
  for (std::size_t i = weights.size(); i-- > 0;)
    if (weights[i] > 0.0) return static_cast<int>(i);
  return 0;
}

std::vector<int> rankOrder(const std::vector<double>& values) {
  std::vector<int> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) {
    const double v = values[std::size_t(i)];
    return std::isnan(v) ? -std::numeric_limits<double>::infinity() : v;
  };
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
    const double kx = key(x), ky = key(y);
    if (kx != ky) return kx > ky;
    // NaN below -inf
    return !std::isnan(values[std::size_t(x)]) && std::isnan(values[std::size_t(y)]);
  });
  return order;
}

double linearRankWeight(int rank, int n) {
  return rank <= 1 ? 0.0 : double(n + 2 - rank);
}

Survivors selectSurvivors(const std::vector<double>& values, core::Rng& rng) {
  const int n = static_cast<int>(values.size());
  if (n < 2) throw std::invalid_argument("selectSurvivors: the family needs at least 2 members");
  const std::vector<int> order = rankOrder(values);
  std::vector<double> w(std::size_t(n - 1));
  for (int r = 2; r <= n; ++r) w[std::size_t(r - 2)] = linearRankWeight(r, n);
  Survivors s;
  s.best = order[0];
  s.second = order[std::size_t(1 + roulette(w, rng))];
  return s;
}

}  // namespace crawler::ga
