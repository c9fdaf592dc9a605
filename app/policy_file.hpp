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

// io's readers (policy_file.hpp there says what they do), each problem an InputError (exit 2)
// naming the file: the policy file, the URDF it names (looked up in the program's data folder
// too: dataPath), the policy for the robot.
PolicyFile loadPolicyFile(const std::string& path);
std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override);
std::unique_ptr<policy::Policy> policyForModel(const PolicyFile& pf, const std::string& policy_path,
                                               const robot::RobotModel& model,
                                               const std::string& urdf);

}  // namespace crawler::app
