// Batch likelihoods: log Pr(h | theta) of the paper's sigmoid-Gaussian class, or of the periodic
// class (policy/periodic_gaussian.hpp), for many episodes or many policies at once, through the
// vectorised single-precision kernel of is/batch_kernel.hpp (its arithmetic is described there).
// The experience archive uses it (LikelihoodCache with LikelihoodKernel::batch); the paper's pool
// keeps the double-precision reference kernel (Policy::logProbEpisode), so Figure 5 reruns bit for
// bit.
//
// Every value has the same bits whichever way it is computed (one episode under many policies,
// many episodes under one policy, alone, on the AVX-512 path or the portable one). Against the
// reference it differs by the rounding of float: about 1e-5 nats on a 20-step crawler episode
// (tests/is/batch_likelihood_test.cpp states the tolerance).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/is/batch_kernel.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::is {

// Whether the batch kernel takes policies of this shape: the sigmoid-Gaussian or the periodic
// class with at most kernel::kMaxJoints action dimensions.
bool batchKernelSupports(const policy::PolicyShape& shape);

// A policy in the kernel's form: its parameters rounded to float and its normaliser Z(mu) as a
// piecewise polynomial (32 pieces of degree 5 interpolating the double-precision Z at Chebyshev
// nodes; within 1e-7 of it for every sigma of the class).
class BatchPolicy {
 public:
  explicit BatchPolicy(const policy::Policy& p);  // std::invalid_argument when not supported
  const kernel::PolicyTables& tables() const { return tables_; }

 private:
  std::vector<float> data_;
  kernel::PolicyTables tables_;
};

// Episodes stored side by side for the kernel, one per slot (slots grow on demand).
class EpisodeColumnStore {
 public:
  EpisodeColumnStore(int observation_size, int action_size);
  void set(int slot, const core::Episode& episode);  // std::invalid_argument on a wrong shape
  void clear();
  int slots() const { return slots_; }
  const kernel::EpisodeColumns& view() const { return view_; }

 private:
  void reshape(int lanes, int steps);
  int s_, j_, slots_ = 0;
  std::vector<float> obs_, act_;
  std::vector<std::int32_t> length_, outside_;
  kernel::EpisodeColumns view_;
};

// Policies stored side by side for the kernel's rows (one episode under many), one per slot, all
// of one class (the first set after construction or clear() decides).
class PolicyRowStore {
 public:
  PolicyRowStore(int observation_size, int action_size);
  void set(int slot, const BatchPolicy& policy);  // std::invalid_argument on a wrong shape
  void clear();
  int slots() const { return slots_; }
  const float* data() const { return packed_.data(); }
  int observationSize() const { return s_; }
  int actionSize() const { return j_; }
  bool periodic() const { return periodic_; }  // the periodic class's layout
  // The periodic class's phases of every slot for the first `steps` decisions, computed once
  // here (and for a slot again when it is set) instead of in every row: for a 2-joint policy
  // they were nearly half a row's work. Later decisions are computed in the row; the bits
  // are the same either way. 0 (the default, and after clear()): none. Ignored for the paper's
  // class.
  void setPhaseSteps(int steps);
  int phaseSteps() const { return phase_steps_; }
  const float* phases() const { return periodic_ && phase_steps_ > 0 ? phases_.data() : nullptr; }

 private:
  void computePhases(std::size_t block);
  int s_, j_, slots_ = 0;
  bool periodic_ = false;
  int phase_steps_ = 0;
  std::vector<float> packed_;
  std::vector<float> phases_;  // per block kernel::rowPhaseFloats(phase_steps_)
};

// log Pr(episode in slot i | policy) for i < store.slots().
Eigen::VectorXd batchLogLikelihoods(const BatchPolicy& policy, const EpisodeColumnStore& store);
// log Pr(episode | policy in slot j) for j < store.slots().
Eigen::VectorXd batchLogLikelihoods(const PolicyRowStore& store, const core::Episode& episode);
// log Pr(episode | policies[j]) for every j.
Eigen::VectorXd batchLogLikelihoods(const std::vector<const BatchPolicy*>& policies,
                                    const core::Episode& episode);
double batchLogLikelihood(const BatchPolicy& policy, const core::Episode& episode);

// Which compiled kernel runs: the fastest the CPU has (the default), or one forced (tests and
// benchmarks compare them). std::invalid_argument when forcing a path the CPU lacks.
enum class KernelPath { automatic, generic, avx512 };
void setKernelPath(KernelPath path);
bool kernelPathAvailable(KernelPath path);
const char* kernelPathName();  // the path in use: "avx512" or "generic"

}  // namespace crawler::is
