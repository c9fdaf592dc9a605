// LikelihoodCache: the population's experience for multi-policy importance sampling.
//
// Slot i holds a policy theta_i and the episode h_i it produced. The cache keeps the N x N
// matrix L(i, j) = log Pr(h_i | theta_j) (action part; the dynamics cancel in every ratio) and,
// per episode i, the log of the Shelton denominator log sum_j Pr(h_i | theta_j).
//
// Replacing one slot changes only row i and column i of L: replace() evaluates the new episode
// under the N policies and the N episodes under the new policy, O(N*M) likelihood work. The
// per-row sums are updated incrementally (sum_j exp(L(i,j) - ref_i)); a row is re-summed from
// L, O(N), when the incremental sum could have lost precision: after cancellation (the sum
// falls below a quarter of its peak since the last re-sum), after N incremental updates, or
// when a new entry exceeds the row's reference by 300 nats. Amortised cost per replacement stays
// O(N*M + N), and the denominators agree with a full recomputation to ~1e-12 relative.
//
// The pool can also grow (append(), for an experience archive that keeps more episodes than the
// living population): storage for `capacity` slots is reserved at construction, so appending is
// O(N*M) too (one row and one column), never a copy of the matrix.
//
// Episode values R_i are Episode::meanReward (the paper's V).
//
// Two kernels compute the likelihoods: the reference (Policy::logProbEpisode, double precision:
// the paper's pool) and the batch kernel (is/batch_likelihood.hpp: float, vectorised, many
// episodes or many policies at once: the experience archive). One cache uses one of them for
// every entry, and so does everything that asks it for likelihoods (logLikelihoodsUnder,
// logLikelihood); a shape the batch kernel does not take (another class, more than 64 action
// dimensions) gets the reference.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/is/batch_likelihood.hpp"
#include "crawler/is/estimators.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::is {

enum class LikelihoodKernel { reference, batch };

// A policy and, for the batch kernel, its tables: what a cache evaluates (LikelihoodCache::prepare).
struct KernelPolicy {
  std::shared_ptr<const policy::Policy> policy;
  std::shared_ptr<const BatchPolicy> batch;  // null with the reference kernel
};

class LikelihoodCache {
 public:
  // Room for `capacity` slots without reallocating (reset() with more episodes makes more room).
  explicit LikelihoodCache(policy::PolicyShape shape, int capacity = 0,
                           LikelihoodKernel kernel = LikelihoodKernel::reference);
  LikelihoodKernel kernel() const { return kernel_; }  // the one in use

  // Fills the cache from scratch: O(N^2 M). thetas and episodes pair up by index.
  void reset(std::vector<Eigen::VectorXd> thetas, std::vector<core::Episode> episodes);
  // Puts a new policy and its episode in `slot`, dropping the old pair: O(N M).
  void replace(int slot, Eigen::VectorXd theta, core::Episode episode);
  // Adds a new slot (index size()): O(N M) when it fits in the capacity.
  void append(Eigen::VectorXd theta, core::Episode episode);
  // The same, given the new policy's column as logLikelihoodsUnder(theta) returned it before
  // the call (entry `slot` is not used): half the likelihood work.
  void replace(int slot, Eigen::VectorXd theta, core::Episode episode,
               const Eigen::VectorXd& column);
  void append(Eigen::VectorXd theta, core::Episode episode, const Eigen::VectorXd& column);

  int size() const { return static_cast<int>(policies_.size()); }
  const policy::PolicyShape& shape() const { return shape_; }
  const Eigen::VectorXd& theta(int j) const {
    return policies_.at(std::size_t(j)).policy->parameters();
  }
  const policy::Policy& policy(int j) const { return *policies_.at(std::size_t(j)).policy; }
  const core::Episode& episode(int i) const { return episodes_.at(std::size_t(i)); }
  const Eigen::VectorXd& returns() const { return returns_; }         // R_i (N)
  using MatrixView = Eigen::Block<const Eigen::MatrixXd>;
  MatrixView logLikelihoods() const {  // L (N x N)
    return store_.topLeftCorner(size(), size());
  }

  double logMixture(int i) const;       // log sum_j Pr(h_i | theta_j)
  Eigen::VectorXd logMixtures() const;  // (N)

  // log Pr(h_i | theta) for every stored episode: the column of a new policy, O(N M).
  Eigen::VectorXd logLikelihoodsUnder(const Eigen::VectorXd& theta) const;
  Eigen::VectorXd logLikelihoodsUnder(const KernelPolicy& p) const;
  // The same kernel on any policies and episodes: a policy made ready for it, one episode under
  // many policies, one pair.
  KernelPolicy prepare(const Eigen::VectorXd& theta) const;
  Eigen::VectorXd logLikelihoodsOf(const std::vector<const KernelPolicy*>& policies,
                                   const core::Episode& episode) const;
  double logLikelihood(const KernelPolicy& p, const core::Episode& episode) const;
  // Shelton's multi-policy weighted estimate of a policy's value from the pool.
  Estimate shelton(const Eigen::VectorXd& theta) const;
  // Same for member j, from its stored column (no likelihood work).
  Estimate sheltonMember(int j) const;

  // The matrix recomputed from scratch (for tests and the benchmark's baseline): O(N^2 M).
  Eigen::MatrixXd recomputeMatrix() const;
  // Log mixtures recomputed from the matrix by plain log-sum-exp.
  Eigen::VectorXd recomputeLogMixtures() const;

  // The whole internal state, for checkpoints (restoring it reproduces every later value bit
  // for bit).
  struct State {
    std::vector<Eigen::VectorXd> thetas;
    std::vector<core::Episode> episodes;
    Eigen::MatrixXd log_lik;
    Eigen::VectorXd row_ref, row_sum, row_peak;
    std::vector<int> row_updates;
  };
  State state() const;
  void restore(State s);  // throws std::invalid_argument when sizes disagree

  std::uint64_t rowResums() const { return row_resums_; }  // diagnostics: rows re-summed

 private:
  void resumRow(int i);
  void updateRowEntry(int i, double old_value, double new_value);
  void reserveSlots(int n);  // storage for n slots, keeping the current entries
  void put(int slot, Eigen::VectorXd theta, core::Episode episode, const Eigen::VectorXd* column);
  Eigen::Block<Eigen::MatrixXd> lik() { return store_.topLeftCorner(size(), size()); }

  void setEpisodes();  // the batch kernel's copy of every episode, from episodes_

  policy::PolicyShape shape_;
  LikelihoodKernel kernel_;
  std::vector<KernelPolicy> policies_;
  std::vector<core::Episode> episodes_;
  EpisodeColumnStore columns_;  // the batch kernel's copy of episodes_ (empty with the reference)
  PolicyRowStore rows_;         // and of the policies' tables
  Eigen::VectorXd returns_;
  Eigen::MatrixXd store_;  // capacity x capacity; L is its top-left N x N block
  Eigen::VectorXd row_ref_, row_sum_, row_peak_;
  std::vector<int> row_updates_;
  std::uint64_t row_resums_ = 0;
};

}  // namespace crawler::is
