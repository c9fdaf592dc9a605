// Files the subcommands share: the policy file `crawler train` writes (DIR/policy.json, read by
// `crawler eval` and `crawler render`; crawler::io holds its format) and atomic text writes
// (temp file + rename).
#pragma once

#include <memory>
#include <string>

#include "crawler/io/policy_file.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/robot/robot_model.hpp"

namespace crawler::app {

using io::hexDouble;
using io::PolicyFile;
using io::writeTextAtomic;

// Reads a policy file; every problem is an InputError naming `path`.
PolicyFile loadPolicyFile(const std::string& path);

// The URDF to load for a policy: `urdf_override` when given, else the one the policy file names
// (as given to `crawler train`, so relative to where training ran; relative to the policy's
// folder, then to the installed data folder (dataPath) are tried too). InputError when it is the
// toy env or the file does not exist.
std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override);

// The policy for `model`; InputError naming `policy_path` when its sizes do not match the
// robot's (S = J + T observations, J actions).
// The policy is of the file's class ("kind": policy/policy.hpp's registry).
std::unique_ptr<policy::Policy> policyForModel(const PolicyFile& pf, const std::string& policy_path,
                                               const robot::RobotModel& model,
                                               const std::string& urdf);

}  // namespace crawler::app
