#include "policy_file.hpp"

#include "commands.hpp"

namespace crawler::app {

// The library's readers, their PolicyFileError as the program's InputError (exit 2).

PolicyFile loadPolicyFile(const std::string& path) {
  try {
    return io::loadPolicyFile(path);
  } catch (const io::PolicyFileError& e) {
    throw InputError(e.what());
  }
}

std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override) {
  try {
    return io::resolvePolicyUrdf(policy_path, pf, urdf_override, dataPath);
  } catch (const io::PolicyFileError& e) {
    throw InputError(e.what());
  }
}

std::unique_ptr<policy::Policy> policyForModel(const PolicyFile& pf, const std::string& policy_path,
                                               const robot::RobotModel& model,
                                               const std::string& urdf) {
  try {
    return io::policyFromFile(pf, policy_path, model, urdf);
  } catch (const io::PolicyFileError& e) {
    throw InputError(e.what());
  }
}

}  // namespace crawler::app
