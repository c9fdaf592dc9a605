#include "crawler/io/policy_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "crawler/core/input_file.hpp"
#include "crawler/core/output_file.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::io {

namespace fs = std::filesystem;
using nlohmann::json;

PolicyFile loadPolicyFile(const std::string& path) {
  std::string f;
  try {
    f = core::readInputFile(path, 16u << 20);
  } catch (const core::InputFileError& e) {
    throw PolicyFileError(path + ": " + e.what());
  }
  json j;
  try {
    j = json::parse(f);
  } catch (const json::exception& e) {
    throw PolicyFileError(path + ": not valid JSON: " + e.what());
  }
  auto bad = [&](const std::string& why) { return PolicyFileError(path + ": " + why); };
  if (!j.is_object()) throw bad("not a policy file (expected a JSON object)");
  if (j.contains("format") && j["format"] != "crawler-policy-1")
    throw bad("unknown format " + j["format"].dump() + " (expected \"crawler-policy-1\")");
  PolicyFile p;
  for (const char* key : {"observation_size", "action_size"})
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long long>() < 1 ||
        j[key].get<long long>() > 10000)
      throw bad(std::string("missing or bad '") + key + "' (an integer in [1, 10000])");
  p.shape = {j["observation_size"].get<int>(), j["action_size"].get<int>()};
  // "kind" names the policy class (absent in files from before there was more than one: the
  // sigmoid-Gaussian)
  if (j.contains("kind")) {
    if (!j["kind"].is_string()) throw bad("'kind' is not a policy class name");
    try {
      p.shape.policy_class = &policy::findPolicyClass(j["kind"].get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw bad(e.what());
    }
  }
  // One source, the other checked against it: "parameters" (decimal, what a person edits) is
  // the policy; "parameters_hex" (exact, what `crawler train` writes beside it) must then hold
  // the same values, or the file says which edit was not carried over.
  if (j.contains("parameters") && !j["parameters"].is_array())
    throw bad("'parameters' is not an array of numbers");
  if (j.contains("parameters_hex") && !j["parameters_hex"].is_array())
    throw bad("'parameters_hex' is not an array of strings");
  std::vector<double> values, exact;
  if (j.contains("parameters"))
    for (const json& v : j["parameters"]) {
      if (!v.is_number()) throw bad("'parameters' holds a non-number: " + v.dump());
      values.push_back(v.get<double>());
    }
  if (j.contains("parameters_hex"))
    for (const json& v : j["parameters_hex"]) {
      if (!v.is_string()) throw bad("'parameters_hex' holds a non-string");
      const std::string s = v.get<std::string>();
      char* end = nullptr;
      const double d = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0') throw bad("'parameters_hex' value '" + s + "'");
      exact.push_back(d);
    }
  if (!j.contains("parameters") && !j.contains("parameters_hex")) throw bad("missing 'parameters'");
  if (j.contains("parameters") && j.contains("parameters_hex")) {
    if (values.size() != exact.size())
      throw bad("'parameters' has " + std::to_string(values.size()) + " values, 'parameters_hex' " +
                std::to_string(exact.size()) + ": edit both, or remove 'parameters_hex'");
    for (std::size_t k = 0; k < values.size(); ++k)
      // the decimal is JSON's shortest round-trip text of the exact value: equal to 1e-15
      if (!(std::abs(values[k] - exact[k]) <= 1e-15 * std::max(1.0, std::abs(exact[k]))))
        throw bad("'parameters' [" + std::to_string(k) + "] = " + json(values[k]).dump() +
                  " but 'parameters_hex' holds " + json(exact[k]).dump() +
                  ": edit both, or remove 'parameters_hex'");
    values = exact;  // bit-exact
  } else if (!j.contains("parameters")) {
    values = exact;
  }
  if (static_cast<long long>(values.size()) != p.shape.parameterCount())
    throw bad("has " + std::to_string(values.size()) + " parameters, " +
              std::to_string(p.shape.parameterCount()) + " expected of a " +
              p.shape.policy_class->name() + " policy for S = " +
              std::to_string(p.shape.observation_size) +
              ", J = " + std::to_string(p.shape.action_size));
  p.theta =
      Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  if (j.contains("urdf") && j["urdf"].is_string()) p.urdf = j["urdf"].get<std::string>();
  if (j.contains("env") && j["env"].is_string()) p.env = j["env"].get<std::string>();
  if (j.contains("seed") && j["seed"].is_number_unsigned()) p.seed = j["seed"].get<std::uint64_t>();
  if (j.contains("final_eval_mean") && j["final_eval_mean"].is_number())
    p.final_eval_mean = j["final_eval_mean"].get<double>();
  if (j.contains("final_eval_std") && j["final_eval_std"].is_number())
    p.final_eval_std = j["final_eval_std"].get<double>();
  if (j.contains("robot")) {
    try {
      p.robot = robotSpecFromJson("\"robot\"", j["robot"]);
    } catch (const std::invalid_argument& e) {
      throw bad(e.what());
    }
  }
  if (j.contains("env_config")) {
    if (!j["env_config"].is_object()) throw bad("\"env_config\" must be an object");
    p.env_config = nlohmann::ordered_json::parse(j["env_config"].dump());
  }
  return p;
}

nlohmann::ordered_json robotSpecToJson(const RobotSpec& spec) {
  return {{"package_paths", spec.package_paths},
          {"fixed_base", spec.fixed_base ? nlohmann::ordered_json(*spec.fixed_base)
                                         : nlohmann::ordered_json(nullptr)},
          {"touch_links", spec.touch_links}};
}

robot::LoadOptions loadOptionsOf(const RobotSpec& spec) {
  robot::LoadOptions options;
  options.package_paths = spec.package_paths;
  options.fixed_base = spec.fixed_base;
  options.touch_links = spec.touch_links;
  return options;
}

RobotSpec robotSpecFromJson(const std::string& where, const nlohmann::ordered_json& r) {
  auto bad = [&](const std::string& what) { return std::invalid_argument(where + ": " + what); };
  if (!r.is_object()) throw bad("must be an object");
  for (auto it = r.begin(); it != r.end(); ++it)
    if (it.key() != "package_paths" && it.key() != "fixed_base" && it.key() != "touch_links")
      throw bad("unknown key '" + it.key() + "' (package_paths, fixed_base, touch_links)");
  auto strings = [&](const char* key) {
    std::vector<std::string> out;
    if (!r.contains(key)) return out;
    if (!r[key].is_array()) throw bad("\"" + std::string(key) + "\" must be a list of strings");
    for (const auto& v : r[key]) {
      if (!v.is_string()) throw bad("\"" + std::string(key) + "\" must be a list of strings");
      out.push_back(v.get<std::string>());
    }
    return out;
  };
  RobotSpec spec;
  spec.package_paths = strings("package_paths");
  spec.touch_links = strings("touch_links");
  if (r.contains("fixed_base") && !r["fixed_base"].is_null()) {
    if (!r["fixed_base"].is_boolean()) throw bad("\"fixed_base\" must be true, false or null");
    spec.fixed_base = r["fixed_base"].get<bool>();
  }
  return spec;
}

PolicyFile policyFileOf(const learn::Learner& l, const std::string& urdf,
                        const std::string& env_description) {
  PolicyFile p;
  p.shape = l.shape();
  p.theta = l.bestParameters();
  p.urdf = urdf;
  p.env = env_description;
  p.seed = l.seed();
  return p;
}

void writePolicyFile(const fs::path& path, const PolicyFile& p, const learn::Learner* l,
                     const json& extra) {
  if (p.theta.size() != p.shape.parameterCount())
    throw std::invalid_argument("policy file: " + std::to_string(p.theta.size()) +
                                " parameters, (2S+1)*J = " +
                                std::to_string(p.shape.parameterCount()) + " expected");
  json params = json::array(), hex = json::array();
  for (Eigen::Index k = 0; k < p.theta.size(); ++k) {
    params.push_back(p.theta(k));
    hex.push_back(hexDouble(p.theta(k)));
  }
  json j{{"format", "crawler-policy-1"},
         {"kind", p.shape.policy_class->name()},
         {"policy", p.shape.policy_class->description()},
         {"observation_size", p.shape.observation_size},
         {"action_size", p.shape.action_size},
         {"parameters", params},
         {"parameters_hex", hex},
         {"urdf", p.urdf},
         {"env", p.env}};
  if (p.seed) j["seed"] = *p.seed;
  if (p.final_eval_mean) j["final_eval_mean"] = *p.final_eval_mean;
  if (p.final_eval_std) j["final_eval_std"] = *p.final_eval_std;
  if (p.robot) j["robot"] = robotSpecToJson(*p.robot);
  if (p.env_config) j["env_config"] = json::parse(p.env_config->dump());
  if (l) {
    const double best = l->bestValue();
    j["best_value"] = std::isfinite(best) ? json(best) : json(nullptr);
    j["env_steps"] = l->envSteps();
    j["eval_env_steps"] = l->evalSteps();
    j["iterations"] = l->iterations();
    j["config"] = learnerConfigJson(l->config());
    if (!l->records().empty()) {
      j["final_eval_mean"] = l->records().back().eval_mean;
      j["final_eval_std"] = l->records().back().eval_std;
    }
  }
  for (const auto& [key, value] : extra.items()) j[key] = value;
  writeTextAtomic(path, j.dump(2) + "\n");
}

void writeTextAtomic(const fs::path& path, const std::string& text) {
  core::writeFileAtomic(path.string(), text);
}

std::string hexDouble(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string resolvePolicyUrdf(const std::string& policy_path, const PolicyFile& pf,
                              const std::string& urdf_override,
                              const std::function<std::string(const std::string&)>& data_path) {
  if (!urdf_override.empty()) return urdf_override;
  if (pf.toy())
    throw PolicyFileError(policy_path + ": trained on the toy env, not a URDF; pass --urdf URDF");
  if (pf.urdf.empty()) throw PolicyFileError(policy_path + ": names no URDF; pass --urdf URDF");
  const fs::path named(pf.urdf);
  std::error_code ec;
  if (fs::exists(named, ec)) return named.string();
  const fs::path beside = fs::path(policy_path).parent_path() / named;
  if (named.is_relative() && fs::exists(beside, ec)) return beside.string();
  if (data_path) {
    if (const std::string shipped = data_path(pf.urdf); fs::exists(shipped, ec)) return shipped;
  }
  throw PolicyFileError(policy_path + ": names URDF " + pf.urdf +
                        ", which does not exist here; pass --urdf URDF");
}

std::unique_ptr<policy::Policy> policyFromFile(const PolicyFile& pf, const std::string& policy_path,
                                               const robot::RobotModel& model,
                                               const std::string& urdf) {
  const policy::PolicyShape model_shape{model.observationSize(), model.actionSize(),
                                        pf.shape.policy_class};
  if (!(pf.shape == model_shape))
    throw PolicyFileError(policy_path + ": policy for S = " +
                          std::to_string(pf.shape.observation_size) + ", J = " +
                          std::to_string(pf.shape.action_size) + ", but " + urdf + " has S = " +
                          std::to_string(model_shape.observation_size) + ", J = " +
                          std::to_string(model_shape.action_size));
  try {
    return pf.shape.make(pf.theta);
  } catch (const std::invalid_argument& e) {
    throw PolicyFileError(policy_path + ": " + e.what());
  }
}

}  // namespace crawler::io
