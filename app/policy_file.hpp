// Files the subcommands share: the policy file `crawler train` writes (DIR/policy.json, read by
// `crawler eval` and `crawler render`) and atomic text writes (temp file + rename).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "crawler/policy/gaussian_policy.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::app {

struct PolicyFile {
  policy::PolicyShape shape;
  Eigen::VectorXd theta;  // exact: from parameters_hex when present
  std::string urdf;       // as recorded by `crawler train`; may be empty or "(toy)"
  std::string env;        // the training env's one-line description ("" when absent)
  std::optional<std::uint64_t> seed;
  std::optional<double> final_eval_mean, final_eval_std;  // the last training evaluation
  bool toy() const { return urdf == "(toy)"; }
};

// Reads a policy file; every problem is an InputError naming `path`.
PolicyFile loadPolicyFile(const std::string& path);

// The URDF to load for a policy: `urdf_override` when given, else the one the policy file names
// (as given to `crawler train`, so relative to where training ran; relative to the policy's
// folder is tried too). InputError when it is the toy env or the file does not exist.
std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override);

// The policy for `model`; InputError naming `policy_path` when its sizes do not match the
// robot's (S = J + T observations, J actions).
policy::GaussianPolicy policyForModel(const PolicyFile& pf, const std::string& policy_path,
                                      const robot::RobotModel& model, const std::string& urdf);

// Writes `text` to path + ".tmp", then renames it over `path`: readers never see half a file.
void writeTextAtomic(const std::filesystem::path& path, const std::string& text);

// "%a": the exact value of a double as text.
std::string hexDouble(double v);

}  // namespace crawler::app
