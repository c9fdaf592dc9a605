// MGG: minimal generation gap (Satoh, Yamamura & Kobayashi 1996), the generation-alternation
// model of the paper (2.2, 3.3 step 4), plus linear-ranking roulette.
//
// One MGG step: pick two distinct parents at random (and, for UNDX, a third distinct secondary
// parent), make C children, form the family = {parent 1, parent 2, children} (n = C + 2),
// survivor 1 = the best of the family, survivor 2 = a rank-based roulette pick among the other
// n - 1; the two survivors replace the two parents. Larger value = better. Ties are broken by
// family index (lower first) so selection is deterministic given the engine.
//
// Linear ranking: with the family sorted best first (rank 1 = best), rank r = 2..n gets weight
// n + 2 - r, i.e. the second best n, the worst 2.
#pragma once

#include <array>
#include <vector>

#include "crawler/core/random.hpp"

namespace crawler::ga {

// Three distinct indices in [0, n), n >= 3: {primary 1, primary 2, secondary}.
std::array<int, 3> pickParents(int n, core::Rng& rng);

// Roulette over `weights` (>= 0, positive sum): index i with probability w_i / sum w.
int roulette(const std::vector<double>& weights, core::Rng& rng);

// Family indices sorted best first (stable: ties keep family order).
std::vector<int> rankOrder(const std::vector<double>& values);

// Weight of rank r (1-based) in a family of n under linear ranking; rank 1 (the best, chosen
// deterministically) gets 0.
double linearRankWeight(int rank, int n);

struct Survivors {
  int best = -1;    // family index of survivor 1
  int second = -1;  // family index of survivor 2 (never equal to best)
};
// values: the family's values (n >= 2). NaN counts as worse than any number.
Survivors selectSurvivors(const std::vector<double>& values, core::Rng& rng);

}  // namespace crawler::ga
