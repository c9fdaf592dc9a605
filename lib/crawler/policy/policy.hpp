// Policy: a stochastic policy with parameters theta, the interface everything that learns or
// values policies uses (rollouts, the importance-sampling pool, SGA's gradient, policy files).
// A PolicyClass names a family of policies and builds one from its parameters; a PolicyShape is
// a class plus the observation and action sizes, i.e. a parameter space. Three classes are
// shipped, registered in policyClasses(): the paper's sigmoid-Gaussian
// (policy/sigmoid_gaussian.hpp, the default) and the periodic Gaussian with its noise floor of
// 0.1 or 0.03 (policy/periodic_gaussian.hpp, a gait-shaped class whose size grows linearly in J).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/core/episode.hpp"
#include "crawler/core/random.hpp"

namespace crawler::policy {

struct PolicyShape;

class Policy {
 public:
  virtual ~Policy() = default;
  virtual const PolicyShape& shape() const = 0;
  virtual const Eigen::VectorXd& parameters() const = 0;

  // An action in [0,1]^J for observation x, drawn with `rng`.
  virtual Eigen::VectorXd sample(const Eigen::VectorXd& x, core::Rng& rng) const = 0;
  // The policy's central action (what `--mean` renders and evaluates).
  virtual Eigen::VectorXd mean(const Eigen::VectorXd& x) const = 0;
  // log pi(a | x) and its gradient with respect to the parameters.
  virtual double logProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const = 0;
  virtual Eigen::VectorXd gradLogProb(const Eigen::VectorXd& x, const Eigen::VectorXd& a) const = 0;

  // The same at decision t of an episode (0 at reset): pi(a | x, t). Every driver (rollouts,
  // SGA, render, Python) calls these; a class whose actions depend on time (the periodic class,
  // policy/periodic_gaussian.hpp) overrides them, the default ignores t. The batch forms below
  // take the columns of an episode from its start: column t is decision t.
  virtual Eigen::VectorXd sampleAt(const Eigen::VectorXd& x, int t, core::Rng& rng) const {
    (void)t;
    return sample(x, rng);
  }
  virtual Eigen::VectorXd meanAt(const Eigen::VectorXd& x, int t) const {
    (void)t;
    return mean(x);
  }
  virtual double logProbAt(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a) const {
    (void)t;
    return logProb(x, a);
  }
  virtual Eigen::VectorXd gradLogProbAt(const Eigen::VectorXd& x, int t,
                                        const Eigen::VectorXd& a) const {
    (void)t;
    return gradLogProb(x, a);
  }

  // log Pr of the episode's actions given its observations (the action part of
  // log Pr(h | theta): the dynamics cancel in every importance ratio), and its per-step terms.
  double logProbEpisode(const core::Episode& episode) const;
  Eigen::VectorXd stepLogProbs(const core::Episode& episode) const;
  // log pi(a_t | x_t, t) for the columns of `observations` (S x T) and `actions` (J x T) at
  // once, into `out` (T), column t being decision t: the batch form every likelihood above goes
  // through (the default calls logProbAt column by column).
  virtual void stepLogProbs(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                            const Eigen::Ref<const Eigen::MatrixXd>& actions,
                            Eigen::Ref<Eigen::VectorXd> out) const;
  // The sum of the first `steps` step terms (what logProbEpisode returns; equal to the sum of
  // stepLogProbs up to rounding). The default sums stepLogProbs.
  virtual double logProbSum(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                            const Eigen::Ref<const Eigen::MatrixXd>& actions,
                            Eigen::Index steps) const;
};

class PolicyClass {
 public:
  virtual ~PolicyClass() = default;
  virtual const char* name() const = 0;         // policy.json's "kind"
  virtual const char* description() const = 0;  // one line, for policy.json
  virtual int parameterCount(int observation_size, int action_size) const = 0;
  // Throws std::invalid_argument when theta has the wrong size or non-finite entries.
  virtual std::unique_ptr<Policy> make(const PolicyShape& shape, Eigen::VectorXd theta) const = 0;
};

// The classes shipped and registered, and one by name (std::invalid_argument listing the names
// otherwise).
const std::vector<const PolicyClass*>& policyClasses();
// Adds a class of the caller's own (it must outlive every use: a static object): from then on
// findPolicyClass, policy files, checkpoints and learners take it as a shipped one. Register at
// start-up, before any thread looks classes up. std::invalid_argument when the name is taken.
void registerPolicyClass(const PolicyClass& policy_class);
const PolicyClass& findPolicyClass(const std::string& name);
const PolicyClass& sigmoidGaussianClass();  // the default: the paper's policy (4.2)

// A parameter space: the policy class and the sizes of the observation (S) and action (J).
struct PolicyShape {
  int observation_size = 0;  // S
  int action_size = 0;       // J
  const PolicyClass* policy_class = &sigmoidGaussianClass();

  int parameterCount() const { return policy_class->parameterCount(observation_size, action_size); }
  std::unique_ptr<Policy> make(Eigen::VectorXd theta) const {
    return policy_class->make(*this, std::move(theta));
  }
  bool operator==(const PolicyShape& o) const {
    return observation_size == o.observation_size && action_size == o.action_size &&
           policy_class == o.policy_class;
  }
};

}  // namespace crawler::policy
