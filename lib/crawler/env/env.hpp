// Env: what learning code sees of a robot. reset/step and declared spaces; nothing of Bullet.
// Observations and actions live in boxes (usually [0,1]^n); an episode is a sequence of steps.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

namespace crawler::env {

struct Box {
  Eigen::VectorXd low, high;  // (n), low <= high
  int size() const { return static_cast<int>(low.size()); }
  bool contains(const Eigen::VectorXd& v) const;
};

struct Spaces {
  Box observation;  // (S)
  Box action;       // (J)
};

// Why a step ended.
enum class StepEnd {
  Reached,       // every actuated joint within tolerance of its target
  TouchChanged,  // a touch bit changed (debounced)
  Timeout,       // the step ran its maximum duration
  Fault,         // physics blew up (non-finite or runaway state); the episode must end
  Fell,          // the robot fell over (CrawlerEnv's max_tilt); the episode must end
};
const char* toString(StepEnd end);

struct StepResult {
  Eigen::VectorXd observation;  // next observation (S)
  double reward = 0.0;          // env-defined, in Env::rewardUnit()
  double sim_seconds = 0.0;     // simulated duration of the step [s]
  int substeps = 0;             // physics substeps taken
  StepEnd end = StepEnd::Reached;
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const Spaces& spaces() const = 0;
  // Starts an episode; the same seed gives the same episode for the same actions.
  virtual Eigen::VectorXd reset(std::uint64_t seed) = 0;
  virtual StepResult step(const Eigen::VectorXd& action) = 0;
  // Counters since construction: decisions and physics substeps.
  virtual std::uint64_t totalSteps() const = 0;
  virtual std::uint64_t totalSubsteps() const = 0;
  virtual std::string describe() const = 0;  // one line, for logs and output files
  virtual std::string rewardUnit() const { return ""; }  // e.g. "cm/step"
  // Why the last faulted episode of this env faulted (one line naming the quantity and its
  // limit), "" when none did or the env cannot say.
  virtual std::string lastFault() const { return ""; }
};

// Makes independent Envs of one kind: one per thread or per parallel trial.
using EnvFactory = std::function<std::unique_ptr<Env>()>;

}  // namespace crawler::env
