#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "crawler/core/input_file.hpp"

#include "crawler/experiment/experiment.hpp"
#include "crawler/io/policy_file.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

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

policy::SigmoidGaussianPolicy loadCeilingPolicy(const std::string& path,
                                               const policy::PolicyShape& shape,
                                               const std::string& urdf) {
  io::PolicyFile f;
  try {
    f = io::loadPolicyFile(path);  // "PATH: problem"
  } catch (const io::PolicyFileError& e) {
    throw std::invalid_argument(std::string("class-ceiling policy ") + e.what());
  }
  if (!(f.shape == shape))
    fail(path, std::string("a ") + f.shape.policy_class->name() + " policy for S = " +
                   std::to_string(f.shape.observation_size) +
                   ", J = " + std::to_string(f.shape.action_size) + ", but " + urdf +
                   " needs a " + shape.policy_class->name() + " policy for S = " +
                   std::to_string(shape.observation_size) +
                   ", J = " + std::to_string(shape.action_size));
  return policy::SigmoidGaussianPolicy(f.shape, f.theta);
}

void ExperimentConfig::validate() const {
  if (methods.empty()) fail(name, "no methods");
  if (trials < 1) fail(name, "trials must be >= 1");
  if (steps < 1) fail(name, "steps must be >= 1");
  if (random_policies < 1) fail(name, "random_policies must be >= 1");
  if (figure6.episodes < 1) fail(name, "figure6.episodes must be >= 1");
  if (figure6.trials < 1) fail(name, "figure6.trials must be >= 1");
  std::set<std::string> examined;
  for (const std::string& f : figure6.methods) {
    const MethodSpec* spec = nullptr;
    for (const auto& m : methods)
      if (m.name == f) spec = &m;
    if (!spec) fail(name, "figure6.methods: '" + f + "' is not one of the methods");
    if (spec->config.method() != "ga-is")
      fail(name, "figure6.methods: '" + f + "' is not a ga-is method");
    if (!examined.insert(f).second) fail(name, "figure6.methods: '" + f + "' given twice");
  }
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
    onlyKeys(where, j["figure6"], {"enabled", "steps", "episodes", "methods", "trials"});
    get(where, j["figure6"], "enabled", c.figure6.enabled);
    get(where, j["figure6"], "steps", c.figure6.steps);
    get(where, j["figure6"], "episodes", c.figure6.episodes);
    if (j["figure6"].contains("methods")) get(where, j["figure6"], "methods", c.figure6.methods);
    if (j["figure6"].contains("trials")) get(where, j["figure6"], "trials", c.figure6.trials);
  }
  if (j.contains("env")) {
    try {
      io::fieldsFromJson(path + ": env", j["env"], c.env);  // the keys of CrawlerEnvConfig::fields
    } catch (const std::invalid_argument& e) {
      fail(path, std::string("env: ") + e.what());
    }
  }
  if (!j.contains("methods") || !j["methods"].is_object()) fail(path, "needs \"methods\": {name: options}");
  for (auto it = j["methods"].begin(); it != j["methods"].end(); ++it)
    c.methods.push_back(
        {it.key(), io::methodFromJson(path + ": methods." + it.key(), it.value())});
  c.validate();
  return c;
}

}  // namespace crawler::experiment
