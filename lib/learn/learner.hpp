// Learner: the one interface of every policy-learning method (GA-IS, naive GA, SGA).
//
// A learner is built from a configuration, the policy shape (from the Env's spaces) and a seed;
// run() spends a budget of environment steps in an Env and emits Records. Records are data:
// the CSV writer, the progress line and the experiment module all consume them.
//
// Evaluation: at env step 0 and whenever the charged env steps cross a multiple of
// EvalConfig::every, the learner's current best policy (best by its own value estimate) runs
// EvalConfig::episodes episodes of EvalConfig::episode_steps steps. Those steps are counted in
// Record::eval_env_steps, never charged to the budget, and draw from a separate random stream
// (seeded from the user seed), so evaluating does not change what the learner does.
// The budget is a hard cap. Iterations (a generation, an episode) are never cut, and one runs
// only when its steps fit in what is left of the budget (nextIterationSteps(), an upper bound:
// an episode that faults ends early): a run ends at the last iteration that fits, at most one
// iteration's cost under the budget (GA-IS: 2M env steps; the naive GA: C M; SGA: M), and never
// over it. A final record is emitted there. A budget that does not cover the first iteration
// (GA: the initial population, N M env steps) is refused by run().
//
// Determinism: the same configuration and seed give the same records bit for bit. The full
// state (population, pool, likelihood matrix, engines, counters, records) is checkpointed by
// save(); load() + run() continues exactly as if never interrupted. Env state does not need
// saving: every episode starts with Env::reset(seed drawn from the learner's stream).
//
// Threads: a learner owns all its mutable state; run many learners in parallel threads, each
// with its own Env.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/env/env.hpp"
#include "crawler/ga/undx.hpp"
#include "crawler/learn/checkpoint.hpp"
#include "crawler/policy/gaussian_policy.hpp"

namespace crawler::learn {

enum class Method { GaIs, NaiveGa, Sga };
const char* toString(Method m);               // "ga-is", "naive-ga", "sga"
Method parseMethod(const std::string& name);  // throws std::invalid_argument

// How GA-IS values children and parents from the pool (paper 3.2):
//   Shelton: multi-policy weighted IS of the episode value, one weight per whole episode;
//   PerDecision: the same mixture weights per step prefix (is::PerDecisionMixture): the reward of
//     step t is weighted by the likelihood ratio of steps 0..t only.
enum class Estimator { Shelton, PerDecision };
const char* toString(Estimator e);                  // "shelton", "per-decision"
Estimator parseEstimator(const std::string& name);  // throws std::invalid_argument

struct EvalConfig {
  std::uint64_t every = 1000;  // charged env steps between evaluations (>= 1)
  int episodes = 10;           // evaluation episodes per record (>= 1)
  int episode_steps = 20;      // decisions per evaluation episode (>= 1)
};

// GA-IS and naive GA (paper 4.3 defaults).
struct GaConfig {
  int population = 30;       // N (>= 3)
  int children = 10;         // C per generation (>= 1)
  int episode_steps = 20;    // M: steps of every training episode
  ga::UndxConfig undx;       // alpha = 0.5, beta = 0.35
  // initial parameters ~ N(0, init_stddev^2) each. The paper gives no value; 2 measured best on
  // the default crawler (README, "What limited learning"): with 1 the initial policies are all
  // near-uniform noise (sigma ~ 0.6, means ~ 0.5) and the naive GA never leaves the random level.
  double init_stddev = 2.0;
  Estimator estimator = Estimator::Shelton;  // GA-IS only
};

// Kimura's stochastic gradient ascent, per-step updates:
//   e_t = grad log pi(a_t | x_t), D_t = e_t + trace_decay D_{t-1} (D reset per episode),
//   theta += learning_rate (r_t - b) D_t  (the step clipped to norm max_update_norm if > 0),
//   b += baseline_rate (r_t - b)          (running reward baseline, starts at the first reward).
struct SgaConfig {
  int episode_steps = 20;        // steps per episode (the trace is reset at each reset)
  double learning_rate = 0.01;   // alpha (measured on the default crawler: 0.003 / 0.01 / 0.03 /
                                 // 0.1 end at 3.2 / 3.2 / 0.05 / 0.2 cm/step; see the README)
  double trace_decay = 0.9;      // gamma in [0, 1)
  double baseline_rate = 0.05;   // in (0, 1]
  double max_update_norm = 1.0;  // per-step clip of |delta theta|; 0 disables
  double init_stddev = 2.0;      // initial parameters ~ N(0, init_stddev^2) each (as GaConfig)
};

struct LearnerConfig {
  Method method = Method::GaIs;
  GaConfig ga;
  SgaConfig sga;
  EvalConfig eval;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct Record {
  std::uint64_t env_steps = 0;       // charged env steps so far
  std::uint64_t eval_env_steps = 0;  // evaluation env steps so far (not charged)
  std::uint64_t iteration = 0;       // generations (GA) or episodes (SGA) done
  double eval_mean = 0.0;            // mean episode value (mean reward per step) of evaluation
  double eval_std = 0.0;             // sample standard deviation over the evaluation episodes
  double best_value = 0.0;           // the learner's own value of the evaluated policy
  double population_mean = std::numeric_limits<double>::quiet_NaN();  // GA: mean own value
  double ess_mean = std::numeric_limits<double>::quiet_NaN();  // GA-IS: children's ESS, last gen
  double ess_min = std::numeric_limits<double>::quiet_NaN();
  // Faults (learn/rollout.hpp: a faulted episode is worth 0): training episodes so far and how
  // many of them faulted, and the faulted episodes of this record's evaluation.
  std::uint64_t episodes = 0;
  std::uint64_t faulted_episodes = 0;
  std::uint64_t eval_faulted = 0;
  bool operator==(const Record& o) const;  // bit-exact comparison (NaN equals NaN)
};
using RecordSink = std::function<void(const Record&)>;

class Learner {
 public:
  Learner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed);
  virtual ~Learner() = default;
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  Method method() const { return config_.method; }
  const LearnerConfig& config() const { return config_; }
  const policy::PolicyShape& shape() const { return shape_; }
  std::uint64_t seed() const { return seed_; }

  // Runs iterations while the next one fits in the budget, or until `max_iterations` iterations
  // were done by this call. Returns true when the budget is spent (no further iteration fits).
  // Throws std::invalid_argument when the Env's spaces do not match the policy shape, or when
  // no iteration was done yet and the first does not fit in the budget.
  bool run(env::Env& env, std::uint64_t budget, const RecordSink& sink = {},
           std::uint64_t max_iterations = std::numeric_limits<std::uint64_t>::max());

  std::uint64_t envSteps() const { return env_steps_; }
  // The most env steps the next iteration will charge (GA: N M for the initial population, then
  // C M per naive-GA generation, 2 M per GA-IS generation; SGA: M).
  virtual std::uint64_t nextIterationSteps() const = 0;
  // Whether the next iteration fits in `budget`.
  bool nextIterationFits(std::uint64_t budget) const {
    return env_steps_ <= budget && nextIterationSteps() <= budget - env_steps_;
  }
  std::uint64_t evalSteps() const { return eval_steps_; }
  std::uint64_t iterations() const { return iterations_; }
  // Training episodes run so far, and how many of them ended by a physics fault.
  std::uint64_t episodes() const { return episodes_; }
  std::uint64_t faultedEpisodes() const { return faulted_episodes_; }
  const std::vector<Record>& records() const { return records_; }

  // The best policy by the learner's own value, and that value.
  virtual Eigen::VectorXd bestParameters() const = 0;
  virtual double bestValue() const = 0;

  // Full state to a checkpoint file (atomic) and back. load() throws CheckpointError naming the
  // file when it is unreadable, truncated or corrupt.
  void save(const std::string& path) const;
  std::string serialize() const;
  static std::unique_ptr<Learner> load(const std::string& path);
  static std::unique_ptr<Learner> deserialize(const std::string& bytes, const std::string& source);

 protected:
  struct Diagnostics {
    double population_mean = std::numeric_limits<double>::quiet_NaN();
    double ess_mean = std::numeric_limits<double>::quiet_NaN();
    double ess_min = std::numeric_limits<double>::quiet_NaN();
  };
  virtual void iterate(env::Env& env) = 0;  // one generation or episode; charges its steps
  virtual Diagnostics diagnostics() const = 0;
  virtual void saveState(BinaryWriter& w) const = 0;
  virtual void loadState(BinaryReader& r) = 0;

  // One training episode, charged to the budget, randomness from the learner stream.
  core::Episode rollout(env::Env& env, const Eigen::VectorXd& theta, int steps);
  Eigen::VectorXd randomParameters(double stddev);
  void charge(std::uint64_t steps) { env_steps_ += steps; }
  // Counts one charged training episode (rollout() does it for its own).
  void countEpisode(bool faulted) {
    ++episodes_;
    faulted_episodes_ += faulted ? 1 : 0;
  }

  core::Rng rng_;  // the learner's stream: parents, crossover, actions, reset seeds

 private:
  void evaluate(env::Env& env, const RecordSink& sink);

  LearnerConfig config_;
  policy::PolicyShape shape_;
  std::uint64_t seed_;
  core::Rng eval_rng_;  // evaluation stream
  std::uint64_t env_steps_ = 0, eval_steps_ = 0, iterations_ = 0, next_eval_ = 0;
  std::uint64_t episodes_ = 0, faulted_episodes_ = 0;
  std::vector<Record> records_;
};

// A fresh learner of config.method.
std::unique_ptr<Learner> makeLearner(const LearnerConfig& config, policy::PolicyShape shape,
                                     std::uint64_t seed);

// The env steps of a fresh learner's first iteration (GA: the initial population, N M; SGA:
// one episode, M), and the same said in words: "the first generation (30 x 20 = 600 env steps)".
std::uint64_t firstIterationSteps(const LearnerConfig& config);
std::string describeFirstIteration(const LearnerConfig& config);

// A record to/from the checkpoint payload (all fields, bit for bit).
void writeRecord(BinaryWriter& w, const Record& r);
Record readRecord(BinaryReader& r);

// Configuration to/from the checkpoint payload (all fields).
void writeConfig(BinaryWriter& w, const LearnerConfig& c);
LearnerConfig readConfig(BinaryReader& r);
bool sameConfig(const LearnerConfig& a, const LearnerConfig& b);

}  // namespace crawler::learn
