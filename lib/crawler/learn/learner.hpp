// Learner: the driver that runs any learning method (an ask/tell learn::Algorithm, chosen by
// name from learn/method.hpp) against an Env, and owns for every method at once the budget, the
// evaluation protocol, the records, fault counts and checkpoints.
//
// One iteration: algorithm.ask(learner stream) names the episodes to run; then, for each episode
// in order, its reset seed and its action seed are drawn from the learner stream (the layout of
// learn/rollout.hpp), before any of them runs; the episodes run (at once on a parallel EnvPool;
// one at a time, in order, when a request has an after_step hook: SGA), each on its own action
// stream (a faulted episode is worth 0), are charged to the budget in request order, and
// algorithm.tell() gets them back in request order. So a run is bit-identical for every number
// of threads.
//
// Evaluation: at env step 0 and whenever the charged env steps cross a multiple of
// EvalConfig::every, the algorithm's current best policy (best by its own value estimate) runs
// EvalConfig::episodes episodes of EvalConfig::episode_steps steps. Those steps are counted in
// Record::eval_env_steps, never charged to the budget, and draw from a separate random stream
// (seeded from the user seed), so evaluating does not change what the learner does. Evaluation
// episodes follow the same layout (learn::runEpisodes) and run at once on a parallel pool.
// The budget is a hard cap. Iterations (a generation, an episode) are never cut, and one runs
// only when its steps fit in what is left of the budget (nextIterationSteps(), an upper bound:
// an episode that faults ends early): a run ends at the last iteration that fits, at most one
// iteration's cost under the budget (GA-IS: 2M env steps; the naive GA: C M; SGA: M), and never
// over it. A final record is emitted there. A budget that does not cover the first iteration
// (GA: the initial population, N M env steps) is refused by run().
//
// Determinism: the same configuration and seed give the same records bit for bit. The full
// state (the algorithm's, engines, counters, records) is checkpointed by save(); load() + run()
// continues exactly as if never interrupted. Env state does not need saving: every episode
// starts with Env::reset(seed drawn from the learner stream).
//
// Threads: a learner owns all its mutable state; run many learners in parallel threads, each
// with its own Env or EnvPool. Within one run, run(EnvPool&) runs a generation's episodes and
// the evaluation episodes on the pool's threads (learn/env_pool.hpp), with the same results as
// run(Env&).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/env/env.hpp"
#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/checkpoint.hpp"
#include "crawler/learn/env_pool.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/learn/settings.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

// Limits every source applies to a run's numbers (flags, options files, experiment configs,
// Python keywords): the env-step budget and eval.every, evaluation episodes per record and steps
// per evaluation episode.
inline constexpr std::int64_t kMaxBudgetSteps = std::int64_t(1) << 40;
inline constexpr int kMaxEvalEpisodes = 100000;
inline constexpr int kMaxEpisodeSteps = 1000000;

struct EvalConfig {
  std::uint64_t every = 1000;  // charged env steps between evaluations (>= 1)
  int episodes = 10;           // evaluation episodes per record (>= 1)
  int episode_steps = 20;      // decisions per evaluation episode (>= 1)
};

// A method and its settings (learn/settings.hpp), and the evaluation protocol. Copies are
// deep: a copy's settings are its own.
class LearnerConfig {
 public:
  LearnerConfig();                                    // GA-IS with its defaults
  explicit LearnerConfig(const std::string& method);  // that method with its defaults; throws
                                                      // std::invalid_argument for an unknown name
  LearnerConfig(const LearnerConfig& o);
  LearnerConfig& operator=(const LearnerConfig& o);
  LearnerConfig(LearnerConfig&&) noexcept = default;
  LearnerConfig& operator=(LearnerConfig&&) noexcept = default;
  ~LearnerConfig();

  const std::string& method() const { return method_; }
  const MethodInfo& info() const;
  MethodSettings& settings() { return *settings_; }
  const MethodSettings& settings() const { return *settings_; }
  // The settings as the method's own struct (GaSettings, SgaSettings, ...); throws
  // std::invalid_argument when they are of another type.
  template <class S>
  S& settingsAs() {
    return const_cast<S&>(static_cast<const LearnerConfig&>(*this).settingsAs<S>());
  }
  template <class S>
  const S& settingsAs() const {
    if (const S* s = dynamic_cast<const S*>(settings_.get())) return *s;
    throw std::invalid_argument("LearnerConfig: method " + method_ +
                                " has settings of another type");
  }
  // One setting by name (core::assignField).
  void set(const std::string& name, const core::FieldValue& value) {
    core::assignField(*settings_, name, value);
  }

  EvalConfig eval;
  void validate() const;  // throws std::invalid_argument naming the field

 private:
  std::string method_;
  std::unique_ptr<MethodSettings> settings_;
};

struct Record {
  std::uint64_t env_steps = 0;       // charged env steps so far
  std::uint64_t eval_env_steps = 0;  // evaluation env steps so far (not charged)
  std::uint64_t iteration = 0;       // generations (GA) or episodes (SGA) done
  double eval_mean = 0.0;            // mean episode value (mean reward per step) of evaluation
  double eval_std = 0.0;             // sample standard deviation over the evaluation episodes
  double best_value = 0.0;           // the learner's own value of the evaluated policy
  // The algorithm's diagnostics (Algorithm::diagnostics()): one value per column of
  // diagnosticColumns(method) (learn/method.hpp), in that order; the shared ones first
  // (diagnostics[kEssMean], ...), so a record of no method has them, missing.
  std::vector<double> diagnostics = missingDiagnostics();
  // Faults (learn/rollout.hpp: a faulted episode is worth 0): training episodes so far and how
  // many of them faulted, and the faulted episodes of this record's evaluation.
  std::uint64_t episodes = 0;
  std::uint64_t faulted_episodes = 0;
  std::uint64_t eval_faulted = 0;
  // Falls (env/episode.hpp's fall rule, worth 0 too; not faults): training episodes so far that
  // fell, and this record's evaluation episodes that fell. 0 in a checkpoint of version < 10.
  std::uint64_t fell_episodes = 0;
  std::uint64_t eval_fell = 0;
  bool operator==(const Record& o) const;  // bit-exact comparison (NaN equals NaN)
};
using RecordSink = std::function<void(const Record&)>;

class Learner {
 public:
  // `budget`: the env steps the run is made for, given to the method as it is built
  // (MethodContext::budget: CEM's noise schedule; 0 when not said). run() takes the budget it
  // runs to (a resumed run may go further than it was made for). A learner restored from a
  // checkpoint rebuilds its method with budget 0, then loads the method's state, which holds
  // the budget when the method uses it.
  Learner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed,
          std::uint64_t budget = 0);
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  const LearnerConfig& config() const { return config_; }
  const MethodInfo& method() const { return config_.info(); }
  const policy::PolicyShape& shape() const { return shape_; }
  std::uint64_t seed() const { return seed_; }

  // Runs iterations while the next one fits in the budget, or until `max_iterations` iterations
  // were done by this call. Returns true when the budget is spent (no further iteration fits).
  // Throws std::invalid_argument when the Env's spaces do not match the policy shape, or when
  // no iteration was done yet and the first does not fit in the budget.
  bool run(env::Env& env, std::uint64_t budget, const RecordSink& sink = {},
           std::uint64_t max_iterations = std::numeric_limits<std::uint64_t>::max());
  // The same on a pool of Envs: the same records and state bit for bit, episodes at once. On a
  // parallel pool an evaluation's episodes run in the background beside the next iterations,
  // so its record reaches `sink` a few iterations after its due point (records keep their
  // order and their values; all are in before run() returns).
  bool run(EnvPool& pool, std::uint64_t budget, const RecordSink& sink = {},
           std::uint64_t max_iterations = std::numeric_limits<std::uint64_t>::max());
  // The same, `keep_going` asked after every iteration (false: stop there, as max_iterations):
  // one call for a whole run that can still show progress and stop on Ctrl-C.
  bool run(EnvPool& pool, std::uint64_t budget, const RecordSink& sink,
           const std::function<bool()>& keep_going);

  std::uint64_t envSteps() const { return env_steps_; }
  // The most env steps the next iteration will charge (GA: N M for the initial population, then
  // C M per naive-GA generation, 2 M per GA-IS generation; SGA: M).
  std::uint64_t nextIterationSteps() const { return algorithm_->nextIterationSteps(); }
  // Whether the next iteration fits in `budget`.
  bool nextIterationFits(std::uint64_t budget) const {
    return env_steps_ <= budget && nextIterationSteps() <= budget - env_steps_;
  }
  std::uint64_t evalSteps() const { return eval_steps_; }
  std::uint64_t iterations() const { return iterations_; }
  // Training episodes run so far, and how many of them ended by a physics fault.
  std::uint64_t episodes() const { return episodes_; }
  std::uint64_t faultedEpisodes() const { return faulted_episodes_; }
  // ... and how many ended by the fall rule (counted since checkpoint version 10).
  std::uint64_t fellEpisodes() const { return fell_episodes_; }
  const std::vector<Record>& records() const { return records_; }

  // The best policy by the algorithm's own value, and that value.
  Eigen::VectorXd bestParameters() const { return algorithm_->best(); }
  double bestValue() const { return algorithm_->bestValue(); }

  Algorithm& algorithm() { return *algorithm_; }
  const Algorithm& algorithm() const { return *algorithm_; }
  // The algorithm as its own class (MggGa, Sga, ...); throws std::invalid_argument otherwise.
  template <class A>
  A& algorithmAs() {
    if (A* a = dynamic_cast<A*>(algorithm_.get())) return *a;
    throw std::invalid_argument("Learner: the " + config_.method() +
                                " algorithm is of another class");
  }
  template <class A>
  const A& algorithmAs() const {
    return const_cast<Learner&>(*this).algorithmAs<A>();
  }

  // Full state to a checkpoint file (atomic) and back. load() throws CheckpointError naming the
  // file when it is unreadable, truncated or corrupt.
  void save(const std::string& path) const;
  // `version`: the format whose layout to write, kOldestCheckpointVersion.. kCheckpointVersion
  // (an older one, for the compatibility tests: before 10 without the fall counts).
  std::string serialize(std::uint32_t version = kCheckpointVersion) const;
  static std::unique_ptr<Learner> load(const std::string& path);
  // `version`: the checkpoint format the bytes came in (learn/checkpoint.hpp).
  static std::unique_ptr<Learner> deserialize(const std::string& bytes, const std::string& source,
                                              std::uint32_t version = kCheckpointVersion);

 private:
  struct Evaluation;
  bool runIterations(EnvPool& pool, std::uint64_t budget, const RecordSink& sink,
                     std::uint64_t max_iterations, const std::function<bool()>& keep_going);
  void iterate(EnvPool& pool);
  std::unique_ptr<Evaluation> startEvaluation(EnvPool& pool);
  void finishEvaluation(Evaluation& ev, const RecordSink& sink);

  LearnerConfig config_;
  policy::PolicyShape shape_;
  std::uint64_t seed_;
  core::Rng rng_;       // the learner stream: the algorithm's draws, episode seeds
  core::Rng eval_rng_;  // evaluation stream
  std::unique_ptr<Algorithm> algorithm_;
  std::uint64_t env_steps_ = 0, eval_steps_ = 0, iterations_ = 0, next_eval_ = 0;
  std::uint64_t episodes_ = 0, faulted_episodes_ = 0, fell_episodes_ = 0;
  std::vector<Record> records_;
};

// A fresh learner (the same as constructing one).
std::unique_ptr<Learner> makeLearner(const LearnerConfig& config, policy::PolicyShape shape,
                                     std::uint64_t seed, std::uint64_t budget = 0);

// The env steps of a fresh learner's first iteration (GA: the initial population, N M; SGA:
// one episode, M), and the same said in words: "the first generation (30 x 20 = 600 env steps)".
std::uint64_t firstIterationSteps(const LearnerConfig& config);
std::string describeFirstIteration(const LearnerConfig& config);

// A record to/from the checkpoint payload (all fields, bit for bit).
void writeRecord(BinaryWriter& w, const Record& r, std::uint32_t version = kCheckpointVersion);
// `version`: the checkpoint format the record is written in (before 10: no fall counts).
Record readRecord(BinaryReader& r, std::uint32_t version = kCheckpointVersion);

// Configuration to/from the checkpoint payload: the method's name, the evaluation protocol, then
// the method's settings in field order, those that format `version` holds (a setting added
// since keeps its default: core::FieldSpec::since).
void writeConfig(BinaryWriter& w, const LearnerConfig& c,
                 std::uint32_t version = kCheckpointVersion);
LearnerConfig readConfig(BinaryReader& r, std::uint32_t version = kCheckpointVersion);
bool sameConfig(const LearnerConfig& a, const LearnerConfig& b);

}  // namespace crawler::learn
