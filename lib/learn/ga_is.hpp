// GaIsLearner: the paper's GA with importance sampling (3.3).
//   iteration 0: N random policies (parameters ~ N(0, init_stddev^2)) each run one M-step
//     episode; the pool is filled (the N x N likelihood matrix).
//   every later iteration (one generation): pick parents p1, p2 and secondary p3; UNDX makes C
//     children; children AND both parents are valued by Shelton's multi-policy weighted IS over
//     the N stored episodes (parents from their cached matrix column, children from one new
//     column each, O(C*N*M)); MGG keeps the best of the family and a linear-ranking roulette
//     pick of the rest; the survivors replace p1 and p2 in the pool, the parents' episodes are
//     dropped, and each survivor runs one fresh episode (2*M charged steps per generation). A
//     surviving parent also gets a fresh episode, so every slot's episode comes from its policy.
// With GaConfig::estimator == PerDecision every value above is the per-decision Shelton estimate
// instead (is::PerDecisionMixture, built once per generation from the pool: O(N^2 M)).
// The best policy is the member with the highest current value over the pool.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "crawler/ga/mgg.hpp"
#include "crawler/is/likelihood_cache.hpp"
#include "crawler/learn/learner.hpp"

namespace crawler::learn {

// One generation as the GA saw it: for the Figure-6 experiment (children's IS values against
// actually running them) and for diagnostics.
struct GenerationInfo {
  std::uint64_t generation = 0;  // 1 for the first generation after initialisation
  std::uint64_t env_steps = 0;   // charged env steps when the children were valued
  std::array<int, 3> parents{};  // pool slots: primary 1, primary 2, secondary
  std::array<Eigen::VectorXd, 2> parent_parameters;
  std::array<is::Estimate, 2> parent_estimates;
  std::vector<Eigen::VectorXd> children;
  std::vector<is::Estimate> child_estimates;  // Shelton IS value and ESS of each child
  ga::Survivors survivors;                    // family indices: 0, 1 = parents, 2.. = children
};
using GenerationObserver = std::function<void(const GenerationInfo&)>;

class GaIsLearner : public Learner {
 public:
  GaIsLearner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed);

  // Called after each generation's valuation and selection, before the survivors' episodes.
  void setGenerationObserver(GenerationObserver observer) { observer_ = std::move(observer); }

  bool initialised() const { return initialised_; }
  const is::LikelihoodCache& pool() const { return pool_; }
  std::vector<Eigen::VectorXd> population() const;
  // IS value (the configured estimator) of any policy against the current pool; NaN before
  // initialisation.
  is::Estimate estimate(const Eigen::VectorXd& theta) const;
  // Current IS value of every member (N).
  std::vector<is::Estimate> memberEstimates() const;

  Eigen::VectorXd bestParameters() const override;
  double bestValue() const override;
  std::uint64_t nextIterationSteps() const override;

 protected:
  void iterate(env::Env& env) override;
  Diagnostics diagnostics() const override;
  void saveState(BinaryWriter& w) const override;
  void loadState(BinaryReader& r) override;

 private:
  struct Best {
    int index;     // pool slot of the member with the highest current IS value
    double value;  // that value
  };
  Best best() const;

  std::vector<Eigen::VectorXd> initial_;  // population before iteration 0
  is::LikelihoodCache pool_;
  bool initialised_ = false;
  std::uint64_t generation_ = 0;
  double last_ess_mean_, last_ess_min_;
  GenerationObserver observer_;
};

}  // namespace crawler::learn
