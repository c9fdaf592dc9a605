// The policy file: DIR/policy.json as `crawler train` writes it (format "crawler-policy-1") and
// `crawler eval`, `crawler render` and the Python module read it back. The parameters are stored
// twice: "parameters" (decimal, what a person edits) and "parameters_hex" (exact, "%a"); a file
// whose two lists disagree is refused, naming the first difference.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "crawler/learn/learner.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::io {

// Bad policy file: one line naming the file and the problem.
class PolicyFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How the robot was loaded (robot::LoadOptions as data): replayed by eval, render and --resume.
struct RobotSpec {
  std::vector<std::string> package_paths;  // absolute folders, in search order
  std::optional<bool> fixed_base;          // nothing: from the file
  std::vector<std::string> touch_links;    // contact sensors added without editing the URDF
  bool operator==(const RobotSpec& o) const {
    return package_paths == o.package_paths && fixed_base == o.fixed_base &&
           touch_links == o.touch_links;
  }
};

// The spec as JSON, {"package_paths": [..], "fixed_base": true|false|null, "touch_links": [..]}
// (policy.json's "robot", the experiment config's "robot"), and back: throws
// std::invalid_argument "WHERE: ..." for a wrong key or type.
nlohmann::ordered_json robotSpecToJson(const RobotSpec& spec);
// The loader's options for the spec (the command, the experiment and the Python module load
// a robot through this).
robot::LoadOptions loadOptionsOf(const RobotSpec& spec);
RobotSpec robotSpecFromJson(const std::string& where, const nlohmann::ordered_json& j);

struct PolicyFile {
  policy::PolicyShape shape;
  Eigen::VectorXd theta;  // ((2S+1)*J); exact: from parameters_hex when present
  std::string urdf;       // as recorded by `crawler train`; may be empty or "(toy)"
  std::string env;        // the training env's one-line description ("" when absent)
  std::optional<std::uint64_t> seed;
  std::optional<double> final_eval_mean, final_eval_std;  // the last training evaluation
  std::optional<RobotSpec> robot;  // "robot": how the URDF was loaded (absent in older files)
  // "env_config": every setting of the env it was trained in (the CrawlerEnvConfig fields);
  // absent in older files and for the toy env
  std::optional<nlohmann::ordered_json> env_config;
  bool toy() const { return urdf == "(toy)"; }
};

// Reads a policy file; every problem is a PolicyFileError naming `path`.
PolicyFile loadPolicyFile(const std::string& path);

// The URDF to load for the policy in `policy_path`: `urdf_override` when given, else the one the
// file names (as given to `crawler train`, so relative to where training ran), then relative to
// the policy's folder, then `data_path(named)` (a program's installed data folder; may return
// its argument; empty: not tried). PolicyFileError naming `policy_path` when the policy is the toy env's, names
// no URDF, or names one found nowhere.
std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override,
                              const std::function<std::string(const std::string&)>& data_path);

// The file's policy (its class, "kind": policy/policy.hpp's registry) for `model`, loaded from
// `urdf`: PolicyFileError naming `policy_path` when its sizes do not match the robot's
// (S = J + T observations, J actions) or its parameters do not fit its class.
std::unique_ptr<policy::Policy> policyFromFile(const PolicyFile& pf, const std::string& policy_path,
                                               const robot::RobotModel& model,
                                               const std::string& urdf);

// Writes `p` (shape, theta, urdf, env, seed) to `path` atomically. With `learner`, also what
// `crawler train` records of the run: the learner's own best value, its counters, its whole
// configuration and the last evaluation. Throws std::runtime_error when the file cannot be
// written, std::invalid_argument when theta's size does not match the shape.
// `extra`: further keys of the writer's own (crawler search's best_value and env_steps).
void writePolicyFile(const std::filesystem::path& path, const PolicyFile& p,
                     const learn::Learner* learner = nullptr,
                     const nlohmann::json& extra = nlohmann::json::object());
// The file `crawler train` writes for `learner`'s best policy.
PolicyFile policyFileOf(const learn::Learner& learner, const std::string& urdf,
                        const std::string& env_description);

// Writes `text` atomically (core::writeFileAtomic): readers never see half a file, a failed
// write leaves no .tmp and names the system's reason.
void writeTextAtomic(const std::filesystem::path& path, const std::string& text);

// "%a": the exact value of a double as text.
std::string hexDouble(double v);

}  // namespace crawler::io
