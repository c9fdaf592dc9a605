// UNDX: unimodal normal distribution crossover (Ono & Kobayashi 1997) for real-coded GAs.
// Primary parents p1, p2 and a secondary parent p3 in R^n:
//   m = (p1 + p2) / 2, d = p2 - p1, e1 = d / |d|, D = distance from p3 to the line p1 p2,
//   child = m + xi d + D sum_{k=2..n} eta_k e_k   over an orthonormal basis e_2..e_n of e1's
//   complement, xi ~ N(0, alpha^2), eta_k ~ N(0, beta^2 / n).
// Drawn without building the basis: t ~ N(0, (beta D)^2 / n I), minus its e1 component, plus
// z e1 with z ~ N(0, (alpha |d|)^2). So along d the child's variance is alpha^2 |d|^2 and in every
// direction orthogonal to d it is beta^2 D^2 / n. Note alpha and beta are standard deviations.
// Degenerate case p1 = p2 (|d| below 1e-300 or zero): no primary axis exists, the xi term
// vanishes, D is the distance from p3 to m, and the orthogonal noise spans all n directions.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "crawler/core/random.hpp"

namespace crawler::ga {

struct UndxConfig {
  double alpha = 0.5;     // std of xi (along the primary axis, in units of |d|)
  double beta = 0.35;     // std of eta times sqrt(n) (across it, in units of D)
  void validate() const;  // throws std::invalid_argument naming the field
};

Eigen::VectorXd undx(const Eigen::VectorXd& p1, const Eigen::VectorXd& p2,
                     const Eigen::VectorXd& p3, const UndxConfig& config, core::Rng& rng);

std::vector<Eigen::VectorXd> undxChildren(const Eigen::VectorXd& p1, const Eigen::VectorXd& p2,
                                          const Eigen::VectorXd& p3, int count,
                                          const UndxConfig& config, core::Rng& rng);

}  // namespace crawler::ga
