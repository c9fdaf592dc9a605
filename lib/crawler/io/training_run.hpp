// TrainingRun: one training run as a folder, the same for `crawler train`, Python's
// crawler.train(out=...) and any C++ program: DIR/checkpoint.bin (the learner's whole state),
// DIR/curve.csv (its records) and DIR/policy.json (its best policy, with the robot and env it was
// trained in), all three rewritten atomically at every evaluation record and when the run stops.
// A run resumed from its folder continues bit for bit: resume() checks that what is asked now is
// what the run was made with (policy shape, method and settings, evaluation, seed, robot, env,
// a budget not below what it has trained) and names each difference.
//
// The run stops at its budget (a hard cap: learn::Learner::run), by the fault rule
// (learn/fault_rule.hpp: most training episodes faulted) or when the caller's progress callback
// says so (Ctrl-C in the program and in Python); everything is saved first in every case.
// The folder itself (creating it, its manifest and lock) is core/output_folder.hpp's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "crawler/io/policy_file.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/learn/env_pool.hpp"
#include "crawler/learn/learner.hpp"

namespace crawler::io {

// What is asked does not fit the run (a resume with other settings, a budget below one
// iteration): the user's to resolve (exit 2 in the program, ValueError in Python).
class TrainingRunError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What a run records of what it trains on (policy.json's urdf, env, robot and env_config).
struct RunSubject {
  std::string urdf;  // absolute and normal (a policy file works from any folder), or "(toy)"
  std::string env_description;                       // env::Env::describe()
  std::optional<RobotSpec> robot;                    // how the URDF was loaded (not for the toy)
  std::optional<nlohmann::ordered_json> env_config;  // every env setting (not for the toy)
  // The env settings' defaults: a setting that an earlier run's record lacks (written before the
  // setting existed) counts as its default when it is resumed.
  std::optional<nlohmann::ordered_json> env_defaults;
  bool toy() const { return urdf == "(toy)"; }
  // env_config from `config`, env_defaults from a default-made Config.
  template <class Config>
  void setEnv(const Config& config) {
    env_config = fieldsToJson(config);
    env_defaults = fieldsToJson(Config{});
  }
};

// How messages name what a user sets: a setting key ("population", "eval_every", "seed",
// "steps", an env setting, "robot") as the caller spells it ("--population" for the program,
// "population=" for Python), and what to do about a difference.
struct RunNames {
  std::function<std::string(const std::string& key)> name;  // empty: the program's flags
  std::string again = "pass the flags of the original run (its options.toml)";
  std::string of(const std::string& key) const;
};

class TrainingRun {
 public:
  static constexpr const char* kCheckpoint = "checkpoint.bin";
  static constexpr const char* kCurve = "curve.csv";
  static constexpr const char* kPolicy = "policy.json";

  // TrainingRunError when `budget` cannot hold the method's first iteration (naming the
  // settings that make it smaller): a fresh run is refused before any work.
  static void checkBudget(const learn::LearnerConfig& config, std::uint64_t budget,
                          const RunNames& names = {});
  // A new run in `dir` (checkBudget first; the folder is prepared by the caller). An empty
  // `dir` is a run kept in memory only: save() writes nothing (Python's train() without out=).
  static TrainingRun start(std::filesystem::path dir, const learn::LearnerConfig& config,
                           const policy::PolicyShape& shape, std::uint64_t seed,
                           std::uint64_t budget, RunSubject subject, const RunNames& names = {});
  // The run checkpointed in `dir`, to go on to `budget`: TrainingRunError naming the file and
  // every difference when the checkpoint is missing or unreadable, or the shape, the
  // configuration, the seed, the robot or the env differ from what is asked, or `budget` is
  // below the steps it has trained.
  static TrainingRun resume(std::filesystem::path dir, const learn::LearnerConfig& config,
                            const policy::PolicyShape& shape, std::uint64_t seed,
                            std::uint64_t budget, RunSubject subject, const RunNames& names = {});
  // The run of a learner trained elsewhere (an experiment's trial run by another MPI rank,
  // its state sent as learn::Learner::serialize()), to be saved in `dir`.
  static TrainingRun adopt(std::filesystem::path dir, std::unique_ptr<learn::Learner> learner,
                           RunSubject subject);

  // Writes the checkpoint, the curve and the policy file (each atomically); nothing for a run
  // without a folder.
  void save() const;

  enum class End { Budget, Faults, Stopped };
  // After every iteration; false stops the run (saved). Gets the learner for a progress line.
  using Progress = std::function<bool(const learn::Learner&)>;
  // Runs to `budget` (learn::Learner::run), saving before each record reaches `on_record`, and
  // when it ends, whyever it ends. A run ended by the fault rule returns End::Faults (see
  // faultMessage()); the caller decides what that means to it.
  End run(learn::EnvPool& pool, std::uint64_t budget, const learn::RecordSink& on_record = {},
          const Progress& progress = {});
  // learn::faultMessage for this run's training episodes, and where the run so far is.
  std::string faultMessage(const std::string& last_fault) const;
  // Whether the run has spent `budget`: no further iteration fits, and its final record is in.
  bool finished(std::uint64_t budget) const;

  // The learner, for a caller that keeps it after the run (the run is empty afterwards).
  std::unique_ptr<learn::Learner> takeLearner() && { return std::move(learner_); }
  learn::Learner& learner() { return *learner_; }
  const learn::Learner& learner() const { return *learner_; }
  const std::filesystem::path& dir() const { return dir_; }
  const RunSubject& subject() const { return subject_; }
  std::filesystem::path checkpointPath() const { return dir_ / kCheckpoint; }
  std::filesystem::path curvePath() const { return dir_ / kCurve; }
  std::filesystem::path policyPath() const { return dir_ / kPolicy; }

 private:
  TrainingRun(std::filesystem::path dir, std::unique_ptr<learn::Learner> learner,
              RunSubject subject);
  std::filesystem::path dir_;
  std::unique_ptr<learn::Learner> learner_;
  RunSubject subject_;
};

}  // namespace crawler::io
