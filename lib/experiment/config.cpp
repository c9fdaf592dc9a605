#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "crawler/core/input_file.hpp"

#include "crawler/experiment/experiment.hpp"
#include "crawler/io/settings_json.hpp"

namespace crawler::experiment {
namespace {

using json = nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& where, const std::string& problem) {
  throw std::invalid_argument(where + ": " + problem);
}

void onlyKeys(const std::string& where, const json& j, const std::set<std::string>& allowed) {
  if (!j.is_object()) fail(where, "must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key())) fail(where, "unknown key '" + it.key() + "'");
}

template <typename T>
void get(const std::string& where, const json& j, const char* key, T& out) {
  if (!j.contains(key) || j[key].is_null()) return;
  try {
    out = j[key].get<T>();
  } catch (const std::exception&) {
    fail(where, std::string("key '") + key + "' has the wrong type");
  }
}

constexpr std::uintmax_t kMaxInputBytes = 16u << 20;  // experiment configs and policy files

}  // namespace

policy::GaussianPolicy loadCeilingPolicy(const std::string& path, const policy::PolicyShape& shape,
                                         const std::string& urdf) {
  std::string in;
  try {
    in = core::readInputFile(path, kMaxInputBytes);
  } catch (const core::InputFileError& e) {
    fail(path, std::string("class-ceiling policy file ") + e.what());
  }
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(path, "not a policy file (expected a JSON object)");
  if (j.contains("format") && j["format"] != "crawler-policy-1")
    fail(path, "unknown format " + j["format"].dump() + " (expected \"crawler-policy-1\")");
  for (const char* key : {"observation_size", "action_size"})
    if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long long>() < 1 ||
        j[key].get<long long>() > 10000)
      fail(path, std::string("missing or bad '") + key + "' (an integer in [1, 10000])");
  const policy::PolicyShape own{j["observation_size"].get<int>(), j["action_size"].get<int>()};
  if (!(own == shape))
    fail(path, "policy for S = " + std::to_string(own.observation_size) +
                   ", J = " + std::to_string(own.action_size) + ", but " + urdf +
                   " has S = " + std::to_string(shape.observation_size) +
                   ", J = " + std::to_string(shape.action_size));
  std::vector<double> values;
  if (j.contains("parameters_hex") && j["parameters_hex"].is_array()) {
    // exact: the hex floats next to the decimal ones
    for (const json& v : j["parameters_hex"]) {
      if (!v.is_string()) fail(path, "'parameters_hex' holds a non-string");
      const std::string t = v.get<std::string>();
      char* end = nullptr;
      const double d = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0') fail(path, "'parameters_hex' value '" + t + "'");
      values.push_back(d);
    }
  } else if (j.contains("parameters") && j["parameters"].is_array()) {
    for (const json& v : j["parameters"]) {
      if (!v.is_number()) fail(path, "'parameters' holds a non-number");
      values.push_back(v.get<double>());
    }
  } else {
    fail(path, "missing 'parameters'");
  }
  if (static_cast<long long>(values.size()) != own.parameterCount())
    fail(path, "has " + std::to_string(values.size()) + " parameters, (2S+1)*J = " +
                   std::to_string(own.parameterCount()) + " expected");
  try {
    return policy::GaussianPolicy(
        own, Eigen::Map<const Eigen::VectorXd>(values.data(),
                                               static_cast<Eigen::Index>(values.size())));
  } catch (const std::invalid_argument& e) {
    fail(path, e.what());
  }
}

void ExperimentConfig::validate() const {
  if (methods.empty()) fail(name, "no methods");
  if (trials < 1) fail(name, "trials must be >= 1");
  if (steps < 1) fail(name, "steps must be >= 1");
  if (random_policies < 1) fail(name, "random_policies must be >= 1");
  if (figure6.episodes < 1) fail(name, "figure6.episodes must be >= 1");
  std::set<std::string> names;
  for (const auto& m : methods) {
    if (m.name.empty() || m.name.find('/') != std::string::npos || m.name[0] == '.')
      fail(name, "bad method name '" + m.name + "'");
    if (!names.insert(m.name).second) fail(name, "method '" + m.name + "' given twice");
    // The budget is a hard cap (learn::Learner::run): a method whose first iteration does not
    // fit in it would learn nothing.
    if (learn::firstIterationSteps(m.config) > steps)
      fail(name, "method '" + m.name + "': " + learn::describeFirstIteration(m.config) +
                     " does not fit in the budget of " + std::to_string(steps) + " steps");
  }
  if (threshold && !std::isfinite(*threshold)) fail(name, "threshold must be finite");
  if (!(threshold_fraction > 0.0 && threshold_fraction <= 1.0))
    fail(name, "threshold_fraction must be in (0, 1]");
  try {
    env.validate();
    learn::LearnerConfig probe;
    probe.eval = eval;
    probe.validate();
  } catch (const std::invalid_argument& e) {
    fail(name, e.what());
  }
}

ExperimentConfig loadExperimentConfig(const std::string& path) {
  std::string in;
  try {
    in = core::readInputFile(path, kMaxInputBytes);
  } catch (const core::InputFileError& e) {
    fail(path, std::string("experiment config ") + e.what());
  }
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  onlyKeys(path, j,
           {"description", "urdf", "gait", "ceiling", "trials", "steps", "seed", "eval",
            "threshold", "threshold_fraction", "random_policies", "figure6", "env", "methods"});
  ExperimentConfig c;
  c.name = path;
  get(path, j, "urdf", c.urdf);
  get(path, j, "gait", c.gait);
  get(path, j, "ceiling", c.ceiling);
  // relative paths in a config file are relative to the file's folder
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  auto resolve = [&](std::string& p) {
    if (!p.empty() && std::filesystem::path(p).is_relative())
      p = (base / p).lexically_normal().string();
  };
  resolve(c.urdf);
  resolve(c.gait);
  resolve(c.ceiling);
  get(path, j, "trials", c.trials);
  get(path, j, "steps", c.steps);
  get(path, j, "seed", c.seed);
  get(path, j, "random_policies", c.random_policies);
  get(path, j, "threshold_fraction", c.threshold_fraction);
  if (j.contains("threshold") && !j["threshold"].is_null()) {
    double t = 0;
    get(path, j, "threshold", t);
    c.threshold = t;
  }
  if (j.contains("eval")) {
    const std::string where = path + ": eval";
    onlyKeys(where, j["eval"], {"every", "episodes", "episode_steps"});
    get(where, j["eval"], "every", c.eval.every);
    get(where, j["eval"], "episodes", c.eval.episodes);
    get(where, j["eval"], "episode_steps", c.eval.episode_steps);
  }
  if (j.contains("figure6")) {
    const std::string where = path + ": figure6";
    onlyKeys(where, j["figure6"], {"enabled", "steps", "episodes"});
    get(where, j["figure6"], "enabled", c.figure6.enabled);
    get(where, j["figure6"], "steps", c.figure6.steps);
    get(where, j["figure6"], "episodes", c.figure6.episodes);
  }
  if (j.contains("env")) {
    const std::string where = path + ": env";
    const json& e = j["env"];
    onlyKeys(where, e,
             {"reward", "physics_hz", "solver_iterations", "ground_friction", "target_tolerance",
              "step_timeout", "touch_debounce", "touch_distance", "min_reward_duration",
              "settle_time", "servo_gain"});
    std::string reward;
    get(where, e, "reward", reward);
    if (reward == "speed")
      c.env.reward = env::RewardKind::Speed;
    else if (!reward.empty() && reward != "displacement")
      fail(where, "reward must be \"displacement\" or \"speed\", not \"" + reward + "\"");
    get(where, e, "physics_hz", c.env.physics_hz);
    get(where, e, "solver_iterations", c.env.solver_iterations);
    get(where, e, "ground_friction", c.env.ground_friction);
    get(where, e, "target_tolerance", c.env.target_tolerance);
    get(where, e, "step_timeout", c.env.step_timeout);
    get(where, e, "touch_debounce", c.env.touch_debounce);
    get(where, e, "touch_distance", c.env.touch_distance);
    get(where, e, "min_reward_duration", c.env.min_reward_duration);
    get(where, e, "settle_time", c.env.settle_time);
    get(where, e, "servo_gain", c.env.servo_gain);
  }
  if (!j.contains("methods") || !j["methods"].is_object()) fail(path, "needs \"methods\": {name: options}");
  for (auto it = j["methods"].begin(); it != j["methods"].end(); ++it)
    c.methods.push_back(
        {it.key(), io::methodFromJson(path + ": methods." + it.key(), it.value())});
  c.validate();
  return c;
}

}  // namespace crawler::experiment
