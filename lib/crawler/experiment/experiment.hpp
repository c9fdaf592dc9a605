// Experiment: many seeded learning runs (methods x trials) in parallel, their curves aggregated,
// steps-to-threshold and speedup summarised, the paper's Figures 5 and 6 reproduced.
//
// A method is a named preset of `crawler train` options (e.g. naive-ga-1 = the naive GA with
// M = 20, naive-ga-2 = with M = 600). Every run is independent: its own CrawlerEnvs built from
// the one shared immutable RobotModel, its own learner and seed, so results do not depend on
// the number of jobs. The runs and, nested in them, the episodes of each generation and
// evaluation (learn::EnvPool in the caller's arena) share one TBB arena of `jobs` threads, so
// one long generation (naive-GA-2's first: N episodes of 600 steps) does not hold up the end.
// Reference lines: a random policy (parameters from the learners' initial distribution), the
// hand-made keyframe gait and, when configured, the class ceiling (the best policy of the paper's
// class found by `crawler search --space policy`), measured on the evaluation protocol.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "crawler/env/crawler_env.hpp"
#include "crawler/io/policy_file.hpp"
#include "crawler/io/training_run.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::experiment {

struct MethodSpec {
  std::string name;             // e.g. "ga-is", "naive-ga-1"
  learn::LearnerConfig config;  // its train options (eval settings come from the experiment)
  // the method entry's "policy_class" (`crawler train --policy-class`); the reference lines
  // (random policies, the class ceiling) stay the paper's class
  const policy::PolicyClass* policy_class = &policy::sigmoidGaussianClass();
};

struct Figure6Spec {
  bool enabled = true;
  std::uint64_t steps = 3000;  // env steps of the GA-IS run at which its children are examined
  int episodes = 30;           // real episodes run per child
  // The GA-IS methods examined (empty: "ga-is", else the first ga-is method). figure6.png and
  // figure6.csv show the first one's trial 0, figure6-<name>.png/.csv the others'.
  std::vector<std::string> methods;
  int trials = 1;  // trials 0..trials-1 of each are examined; the summary's accuracy figures
                   // pool every trial's children
};

// A speedup to report: how many times fewer env steps `method`'s curves need than
// `baseline`'s to reach the threshold (both names of the experiment's methods).
struct SpeedupPair {
  std::string method, baseline;
  bool operator==(const SpeedupPair& o) const {
    return method == o.method && baseline == o.baseline;
  }
};

struct ExperimentConfig {
  std::string name;                 // preset name or config file
  std::string urdf = "robots/crawler.urdf";
  std::string gait;                 // keyframe gait file for the reference line ("" = none)
  std::string ceiling;              // class-ceiling policy file (crawler-policy-1, "" = none)
  env::CrawlerEnvConfig env;
  io::RobotSpec robot;              // how the URDF is loaded ("robot": package paths, base, touch links)
  std::vector<MethodSpec> methods;
  int trials = 10;
  std::uint64_t steps = 30000;      // budget of charged env steps per run
  std::uint64_t seed = 1;           // trial k of every method uses seed mixSeed(seed, k)
  learn::EvalConfig eval;           // shared by every method
  std::optional<double> threshold;  // unset: threshold_fraction of the way from the random
                                    // policy to the top reference (ceiling, else hand gait)
  double threshold_fraction = 0.5;
  int random_policies = 30;         // random-policy reference: policies x eval.episodes
  Figure6Spec figure6;
  // The config's "speedup" list; unset: ga-is vs naive-ga-1 when both are methods (speedupPairs).
  std::optional<std::vector<SpeedupPair>> speedup;
  std::vector<SpeedupPair> speedupPairs() const;
  void validate() const;            // throws std::invalid_argument naming the field
};

// Experiments over several robots: a config with "robots": {NAME: {"urdf": FILE, and as it
// needs "gait", "ceiling", "threshold", "env", "robot"}} is one experiment per robot, every other
// key shared; a robot's "env" keys go over the shared "env", its "robot" replaces the shared
// one. A config without "robots" is a suite of one unnamed experiment. Errors name the file and
// "robots.NAME".
struct ExperimentSuite {
  std::string name;                       // the config file
  std::vector<std::string> robots;        // empty: one experiment, not a suite (configs[0])
  std::vector<ExperimentConfig> configs;  // one per robot, in the file's order
};
ExperimentSuite loadExperimentSuite(const std::string& path);
// Reads a preset / config file (JSON) of one experiment (a config with "robots" is refused,
// naming the file). Errors name the file and the key.
ExperimentConfig loadExperimentConfig(const std::string& path);
// The class-ceiling policy (format crawler-policy-1: observation_size, action_size,
// parameters_hex or parameters) for a robot of `shape` (from `urdf`). Every problem, a size
// mismatch included, is a one-line std::invalid_argument naming `path`.
policy::SigmoidGaussianPolicy loadCeilingPolicy(const std::string& path, const policy::PolicyShape& shape,
                                         const std::string& urdf);

struct RunResult {
  std::string method;
  int trial = 0;
  std::uint64_t seed = 0;
  std::vector<learn::Record> records;
  double wall_seconds = 0.0;  // over every process that ran it (a resumed trial's included)
  // The learner's whole state (learn::Learner::serialize) of a run made on a rank > 0, for rank
  // 0 to write its trial folder; empty otherwise.
  std::string state;
};

struct Reference {
  std::string unit;                            // the env's reward unit, e.g. cm/step
  double random_mean = 0.0, random_std = 0.0;  // random policies' evaluation value
  std::optional<double> gait_mean;             // the hand gait's value (mean reward per step)
  std::optional<double> ceiling_mean;          // the class ceiling's value (sampled actions)
  // The top of the threshold rule: the class ceiling when there is one, else the hand gait.
  std::optional<double> top() const { return ceiling_mean ? ceiling_mean : gait_mean; }
};

struct Figure6Child {
  double is_value = 0.0, ess = 0.0;
  double real_mean = 0.0, real_std = 0.0, real_min = 0.0, real_max = 0.0;
};

struct Figure6Data {
  std::string method;
  int trial = 0;
  std::uint64_t generation = 0, env_steps = 0;
  std::vector<Figure6Child> children;
};

// How well the IS values predicted the real means, over the children of every examined trial.
struct Figure6Accuracy {
  int children = 0;
  double correlation = 0.0;  // Pearson, IS value vs real mean (NaN when either is constant)
  double mean_bias = 0.0;    // mean of IS value - real mean
  double mean_abs_error = 0.0;
  double mean_ess = 0.0;
};
Figure6Accuracy figure6Accuracy(const std::vector<Figure6Data>& trials);

struct MethodSummary {
  std::string name;
  std::optional<std::uint64_t> steps_to_threshold;  // of the mean curve
  std::vector<std::optional<std::uint64_t>> trial_steps_to_threshold;
  int trials_reaching = 0;  // trials whose own curve reaches the threshold within the budget
  double final_eval_mean = 0.0, final_eval_std = 0.0;  // over trials
};

// A pair's method vs its baseline at one threshold `fraction` of the way from the random policy
// to the top.
struct FractionSpeedup {
  double fraction = 0.0, threshold = 0.0;
  std::optional<std::uint64_t> method_steps, baseline_steps;  // of the mean curves
  std::optional<double> speedup;
  std::optional<double> speedup_lower_bound;  // budget / method steps when only it reaches it
};

struct Speedups {
  SpeedupPair pair;
  // At the threshold, from the mean curves. When the method reaches the threshold and the
  // baseline never does within the budget: the speedup is at least budget / method steps.
  std::optional<double> speedup, lower_bound;
  // Per trial index k: the baseline's trial k's steps / the method's trial k's (null unless
  // both reach it, and when the method does at step 0)
  std::vector<std::optional<double>> trials;
  std::optional<double> trials_median;  // over the non-null ones
  int trials_reaching_both = 0;         // pairs (k) whose two trials both reach it
  std::vector<FractionSpeedup> by_fraction;  // 0.25, 0.5, 0.75; empty without a top reference
};

struct ExperimentResult {
  std::vector<RunResult> runs;
  Reference reference;
  double threshold = 0.0;
  std::vector<MethodSummary> methods;
  std::vector<Speedups> speedups;  // one per ExperimentConfig::speedupPairs(), in their order
  std::vector<Figure6Data> figure6_trials;  // every examined method and trial, in that order
  // The first method's trial 0 (figure6.png), null without Figure 6.
  const Figure6Data* figure6() const {
    return figure6_trials.empty() ? nullptr : &figure6_trials.front();
  }
  double wall_seconds = 0.0;
  int jobs = 1;
  int ranks = 1;        // processes the runs were shared among (Transport)
  bool worker = false;  // this process was a rank > 0: it ran its share and wrote nothing
};

using Progress = std::function<void(const std::string& line)>;

// The runs of one experiment shared among processes (MPI ranks, lib/crawler/experiment/mpi_transport.hpp).
// Tasks (method x trial, longest first) go round-robin over the ranks, the Figure-6 run to rank
// 0; each rank runs its share on its own `jobs` threads; every rank > 0 sends its runs to rank 0
// once, which writes every output. Results do not depend on who ran what (each run is seeded
// by its trial), so the outputs are byte-identical to a one-process run.
class Transport {
 public:
  virtual ~Transport() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void sendToRoot(const std::string& bytes) = 0;  // rank > 0, once
  virtual std::string receiveFrom(int rank) = 0;         // rank 0, once per rank > 0
  // Every rank calls it at the same point (--resume: which runs are already done); returns
  // rank 0's `bytes` on every rank.
  virtual std::string broadcastFromRoot(const std::string& bytes) = 0;
};

// Runs everything with `jobs` worker threads (per process, with a Transport) and writes into
// `out`: <method>/trial_<k>/ (each trial a training run, io::TrainingRun's folder), curves.csv,
// summary.json, figure6.csv, config.json, timing.json (wall times, jobs, ranks: all that differs
// between two runs of one experiment), figure5.png and figure6.png (when gnuplot is there;
// otherwise `progress` says so).
//
// config.json is written before the first run. A trial's folder <method>/trial_<k>/ is the
// folder `crawler train --out` writes (checkpoint.bin, curve.csv, policy.json, saved atomically
// at every evaluation record and when the run ends; `crawler eval --policy` reads its
// policy.json), plus timing.json (the trial's wall seconds) and, for a trial Figure 6 examines,
// figure6.bin (its children's IS values and real episodes, written when done). Trials run on a
// rank > 0 are kept in memory and written by rank 0. `resume`: `out` must hold this experiment
// (its config.json, the description aside; else std::invalid_argument naming the file and the
// first difference); rank 0 takes every finished trial from its checkpoint, continues every
// unfinished one from its checkpoint (bit for bit, on rank 0), says, naming the file, which
// checkpoint is missing, corrupt or another run's (that trial runs again from its start), and
// refuses (std::invalid_argument naming the folder) a trial folder of an older crawler (run.bin);
// every output is the same bytes as a run from scratch (timing.json aside).
ExperimentResult runExperiment(const ExperimentConfig& config, const std::string& out, int jobs,
                               const Progress& progress = {}, Transport* transport = nullptr,
                               bool resume = false);

// A suite's robots compared (OUT/robots.csv), one row per robot and method: its final value
// (mean, sd and standard error over the trials), the robot's reference lines, the final value as
// a fraction of the top one (class ceiling, else hand gait), and how many standard errors of the
// difference it lies above the suite's random-search method of the same policy class (the
// method entry whose method is random-search; none, no figure).
struct SuiteRow {
  std::string robot, method, method_kind, policy_class;  // kind: its method ("ga-is", ...)
  int trials = 0;
  double final_mean = 0.0, final_sd = 0.0, final_se = 0.0;
  std::optional<std::uint64_t> steps_to_threshold;  // of the mean curve
  int trials_reaching = 0;
  double random_policy = 0.0;
  std::optional<double> hand_gait, class_ceiling, fraction_of_top;
  std::string versus;              // the random-search method compared with ("" when none)
  std::optional<double> ahead_se;  // (final - its final) / sqrt(se^2 + its se^2)
};
std::vector<SuiteRow> suiteRows(const ExperimentSuite& suite,
                                const std::vector<ExperimentResult>& results);
std::string suiteCsv(const std::vector<SuiteRow>& rows);
// Per robot of the suite, in its order, the row of its best GA-IS variant (method "ga-is", the
// paper's pool or the archive, any policy class): the highest final mean, the first on a tie. A
// robot without a GA-IS row has none.
std::vector<SuiteRow> bestGaIsRows(const ExperimentSuite& suite, const std::vector<SuiteRow>& rows);

// Runs a suite's robots one after the other, each by runExperiment into OUT/NAME (`resume` per
// robot: one with no folder yet starts from its beginning; progress lines begin "[NAME] "), then
// writes OUT/robots.csv and OUT/robots.png (every method's final value as a fraction of its
// robot's top reference). The results in the suite's order; a worker rank's are its own.
std::vector<ExperimentResult> runExperimentSuite(const ExperimentSuite& suite,
                                                 const std::string& out, int jobs,
                                                 const Progress& progress = {},
                                                 Transport* transport = nullptr,
                                                 bool resume = false);

// What a trial's policy.json records of the robot and env it trained on (urdf absolute, the
// env's description and settings, how the robot was loaded); `env` is one of the experiment's.
io::RunSubject trialSubject(const ExperimentConfig& config, const env::Env& env);

// A rank's runs as bytes and back (Transport payloads): task index and RunResult (its learner
// state included), records bit for bit. parseRuns throws std::runtime_error naming `source` on
// a malformed payload.
std::string serializeRuns(const std::vector<std::pair<std::size_t, RunResult>>& runs);
std::vector<std::pair<std::size_t, RunResult>> parseRuns(const std::string& bytes,
                                                         const std::string& source);

// Aggregation, exposed for tests.
struct CurvePoint {
  std::uint64_t env_steps = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
};
// Curve value of a run at checkpoint c: eval_mean of its last record with env_steps <= c.
std::vector<CurvePoint> aggregate(const std::vector<const RunResult*>& runs,
                                  std::uint64_t every, std::uint64_t budget);
std::optional<std::uint64_t> firstReaching(const std::vector<CurvePoint>& curve, double threshold);
std::optional<std::uint64_t> firstReaching(const std::vector<learn::Record>& records,
                                           double threshold);

// Threshold rule, exposed for tests: `fraction` of the way from the random policy to
// reference.top(); nullopt when there is no top reference.
std::optional<double> derivedThreshold(const Reference& reference, double fraction);
// Speedup arithmetic, exposed for tests: the pair's method vs its baseline (their runs found by
// method name in `runs`, trials matched by RunResult::trial) at `threshold` and at
// derivedThreshold(reference, f) for f = 0.25, 0.5, 0.75, curves aggregated every `every`
// steps up to `budget`. A trial's first record past the budget does not count.
Speedups computeSpeedups(const std::vector<RunResult>& runs, const SpeedupPair& pair,
                         const Reference& reference, double threshold, std::uint64_t every,
                         std::uint64_t budget);

}  // namespace crawler::experiment
