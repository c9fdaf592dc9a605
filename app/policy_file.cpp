#include "policy_file.hpp"

#include <filesystem>

#include "commands.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::app {

namespace fs = std::filesystem;

PolicyFile loadPolicyFile(const std::string& path) {
  try {
    return io::loadPolicyFile(path);
  } catch (const io::PolicyFileError& e) {
    throw InputError(e.what());
  }
}

std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override) {
  if (!urdf_override.empty()) return urdf_override;
  if (pf.toy())
    throw InputError(policy_path + ": trained on the toy env, not a URDF; pass --urdf URDF");
  if (pf.urdf.empty()) throw InputError(policy_path + ": names no URDF; pass --urdf URDF");
  const fs::path named(pf.urdf);
  if (fs::exists(named)) return named.string();
  const fs::path beside = fs::path(policy_path).parent_path() / named;
  if (named.is_relative() && fs::exists(beside)) return beside.string();
  if (const std::string shipped = dataPath(pf.urdf); fs::exists(shipped)) return shipped;
  throw InputError(policy_path + ": names URDF " + pf.urdf +
                   ", which does not exist here; pass --urdf URDF");
}

std::unique_ptr<policy::Policy> policyForModel(const PolicyFile& pf, const std::string& policy_path,
                                               const robot::RobotModel& model,
                                               const std::string& urdf) {
  const policy::PolicyShape model_shape{model.observationSize(), model.actionSize(),
                                        pf.shape.policy_class};
  if (!(pf.shape == model_shape))
    throw InputError(policy_path + ": policy for S = " + std::to_string(pf.shape.observation_size) +
                     ", J = " + std::to_string(pf.shape.action_size) + ", but " + urdf +
                     " has S = " + std::to_string(model_shape.observation_size) +
                     ", J = " + std::to_string(model_shape.action_size));
  try {
    return pf.shape.make(pf.theta);
  } catch (const std::invalid_argument& e) {
    throw InputError(policy_path + ": " + e.what());
  }
}

}  // namespace crawler::app
