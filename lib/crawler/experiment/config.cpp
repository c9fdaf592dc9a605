#include <algorithm>
#include <cctype>
#include <utility>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "crawler/core/input_file.hpp"

#include "crawler/experiment/experiment.hpp"
#include "crawler/learn/method.hpp"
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

// The config file's text, for the line of a key in messages ("PATH:LINE: eval: every must be
// ..."): the line of the first `"key"` after the line of its parent's `"parent"` (a key in JSON
// text is a quoted string followed by ':'), 0 when not found.
struct Source {
  std::string path, text;
  int line(const std::string& parent, const std::string& key) const {
    std::size_t at = 0;
    if (!parent.empty()) at = find(parent, 0);
    if (at == std::string::npos) return 0;
    at = find(key, at);
    if (at == std::string::npos) return 0;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  }
  std::size_t find(const std::string& key, std::size_t from) const {
    const std::string quoted = "\"" + key + "\"";
    for (std::size_t p = text.find(quoted, from); p != std::string::npos;
         p = text.find(quoted, p + 1)) {
      const std::size_t colon = text.find_first_not_of(" \t\r\n", p + quoted.size());
      if (colon != std::string::npos && text[colon] == ':') return p;
    }
    return std::string::npos;
  }
  [[noreturn]] void fail(const std::string& parent, const std::string& key,
                         const std::string& problem) const {
    const int l = line(parent, key);
    throw std::invalid_argument(path + (l ? ":" + std::to_string(l) : std::string()) + ": " +
                                (parent.empty() ? "" : parent + ": ") + problem);
  }
};

// Numbers by the one rule of every source (core/number_text.hpp), with the flags' ranges.
template <typename T>
void getWhole(const Source& src, const json& j, const std::string& parent, const char* key,
              std::int64_t lo, std::int64_t hi, T& out) {
  if (!j.contains(key) || j[key].is_null()) return;
  try {
    out = static_cast<T>(core::wholeNumber(key, io::jsonNumber(key, j[key]), lo, hi));
  } catch (const std::invalid_argument& e) {
    src.fail(parent, key, e.what());
  }
}

void getSeed(const Source& src, const json& j, const char* key, std::uint64_t& out) {
  if (!j.contains(key) || j[key].is_null()) return;
  try {
    out = core::unsignedNumber(key, io::jsonNumber(key, j[key]));
  } catch (const std::invalid_argument& e) {
    src.fail("", key, e.what());
  }
}

void getReal(const Source& src, const json& j, const char* key, double lo, double hi,
             double& out) {
  if (!j.contains(key) || j[key].is_null()) return;
  try {
    out = core::realNumber(key, io::jsonNumber(key, j[key]), lo, hi);
  } catch (const std::invalid_argument& e) {
    src.fail("", key, e.what());
  }
}

constexpr std::int64_t kMaxTrials = 10000;     // as --trials
constexpr std::int64_t kMaxEpisodes = 10000000;  // random_policies, figure6.episodes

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

std::vector<SpeedupPair> ExperimentConfig::speedupPairs() const {
  if (speedup) return *speedup;
  const SpeedupPair standard{"ga-is", "naive-ga-1"};  // the paper's comparison
  bool method = false, baseline = false;
  for (const auto& m : methods) {
    method |= m.name == standard.method;
    baseline |= m.name == standard.baseline;
  }
  if (method && baseline) return {standard};
  return {};
}

namespace {
// Why `pair` is not one of `methods`' speedups ("" when it is).
std::string badPair(const SpeedupPair& pair, const std::vector<MethodSpec>& methods) {
  std::string names;
  bool method = false, baseline = false;
  for (const auto& m : methods) {
    names += (names.empty() ? "" : ", ") + m.name;
    method |= m.name == pair.method;
    baseline |= m.name == pair.baseline;
  }
  if (!method || !baseline)
    return "speedup: '" + (method ? pair.baseline : pair.method) +
           "' is not one of the methods (" + names + ")";
  if (pair.method == pair.baseline) return "speedup: '" + pair.method + "' against itself";
  return "";
}
}  // namespace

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
    if (!learn::findMethod(spec->config.method()).examined_by_figure6)
      fail(name, "figure6.methods: '" + f + "' is not a method that values candidates by "
                 "estimate (method " + spec->config.method() + "; ga-is is one)");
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
  std::set<std::pair<std::string, std::string>> pairs;
  for (const SpeedupPair& p : speedup.value_or(std::vector<SpeedupPair>{})) {
    const std::string why = badPair(p, methods);
    if (!why.empty()) fail(name, why);
    if (!pairs.insert({p.method, p.baseline}).second)
      fail(name, "speedup: " + p.method + " vs " + p.baseline + " given twice");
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

namespace {

// One experiment from its JSON object `j` (the whole file's, or a suite's robot's view of it);
// `in` is the file's text (for the lines in messages), `name` the experiment's name.
ExperimentConfig configFromJson(const std::string& path, const std::string& in, const json& j,
                                const std::string& name) {
  onlyKeys(path, j,
           {"description", "urdf", "gait", "ceiling", "trials", "steps", "seed", "eval",
            "threshold", "threshold_fraction", "random_policies", "figure6", "env", "robot",
            "methods", "speedup"});
  ExperimentConfig c;
  c.name = name;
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
  const Source src{path, in};
  getWhole(src, j, "", "trials", 1, kMaxTrials, c.trials);
  getWhole(src, j, "", "steps", 1, learn::kMaxBudgetSteps, c.steps);
  getSeed(src, j, "seed", c.seed);
  getWhole(src, j, "", "random_policies", 1, kMaxEpisodes, c.random_policies);
  getReal(src, j, "threshold_fraction", 1e-9, 1.0, c.threshold_fraction);
  if (j.contains("threshold") && !j["threshold"].is_null()) {
    double t = 0;
    getReal(src, j, "threshold", -1e12, 1e12, t);  // as --threshold
    c.threshold = t;
  }
  if (j.contains("eval")) {
    const std::string where = path + ": eval";
    onlyKeys(where, j["eval"], {"every", "episodes", "episode_steps"});
    getWhole(src, j["eval"], "eval", "every", 1, learn::kMaxBudgetSteps, c.eval.every);
    getWhole(src, j["eval"], "eval", "episodes", 1, learn::kMaxEvalEpisodes, c.eval.episodes);
    getWhole(src, j["eval"], "eval", "episode_steps", 1, learn::kMaxEpisodeSteps, c.eval.episode_steps);
  }
  if (j.contains("figure6")) {
    const std::string where = path + ": figure6";
    onlyKeys(where, j["figure6"], {"enabled", "steps", "episodes", "methods", "trials"});
    get(where, j["figure6"], "enabled", c.figure6.enabled);
    getWhole(src, j["figure6"], "figure6", "steps", 1, learn::kMaxBudgetSteps, c.figure6.steps);
    getWhole(src, j["figure6"], "figure6", "episodes", 1, kMaxEpisodes, c.figure6.episodes);
    if (j["figure6"].contains("methods")) get(where, j["figure6"], "methods", c.figure6.methods);
    getWhole(src, j["figure6"], "figure6", "trials", 1, kMaxTrials, c.figure6.trials);
  }
  if (j.contains("robot")) {
    c.robot = io::robotSpecFromJson(path + ": robot", j["robot"]);
    for (std::string& p : c.robot.package_paths) resolve(p);  // relative to the file's folder
  }
  if (j.contains("env")) {
    try {
      io::fieldsFromJson(path + ": env", j["env"], c.env);  // the keys of CrawlerEnvConfig::fields
    } catch (const std::invalid_argument& e) {
      fail(path, std::string("env: ") + e.what());
    }
  }
  if (!j.contains("methods") || !j["methods"].is_object()) fail(path, "needs \"methods\": {name: options}");
  for (auto it = j["methods"].begin(); it != j["methods"].end(); ++it) {
    const std::string where = path + ": methods." + it.key();
    json entry = it.value();
    const policy::PolicyClass* policy_class = &policy::sigmoidGaussianClass();
    if (entry.is_object() && entry.contains("policy_class")) {
      if (!entry["policy_class"].is_string()) fail(where, "\"policy_class\" must be a class name");
      try {
        policy_class = &policy::findPolicyClass(entry["policy_class"].get<std::string>());
      } catch (const std::invalid_argument& e) {
        fail(where, e.what());
      }
      entry.erase("policy_class");
    }
    c.methods.push_back({it.key(), io::methodFromJson(where, entry), policy_class});
  }
  if (j.contains("speedup")) {
    // [{"method": NAME, "baseline": NAME}, ...], names of the methods above
    const json& sp = j["speedup"];
    const char* form = "speedup must be a list of {\"method\": NAME, \"baseline\": NAME}";
    if (!sp.is_array()) src.fail("", "speedup", form);
    c.speedup.emplace();
    for (const json& e : sp) {
      if (!e.is_object() || !e.contains("method") || !e.contains("baseline") ||
          !e["method"].is_string() || !e["baseline"].is_string() || e.size() != 2)
        src.fail("", "speedup", form);
      c.speedup->push_back({e["method"].get<std::string>(), e["baseline"].get<std::string>()});
      const std::string why = badPair(c.speedup->back(), c.methods);
      if (!why.empty()) src.fail("", "speedup", why);
    }
  }
  c.validate();
  return c;
}

// The config file's text and JSON.
std::pair<std::string, json> readConfig(const std::string& path) {
  std::string in;
  try {
    in = core::readInputFile(path, kMaxInputBytes);
  } catch (const core::InputFileError& e) {
    fail(path, std::string("experiment config ") + e.what());
  }
  try {
    return {in, json::parse(in)};
  } catch (const json::parse_error& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
}

// A robot's name names its folder: letters, digits, '_', '-', '.', not first.
bool goodRobotName(const std::string& n) {
  if (n.empty() || n[0] == '.' || n.size() > 100) return false;
  for (const char ch : n)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      return false;
  return true;
}

}  // namespace

ExperimentSuite loadExperimentSuite(const std::string& path) {
  const auto [in, j] = readConfig(path);
  ExperimentSuite s;
  s.name = path;
  if (!j.is_object() || !j.contains("robots")) {
    s.configs.push_back(configFromJson(path, in, j, path));
    return s;
  }
  const json& robots = j["robots"];
  if (!robots.is_object() || robots.empty())
    fail(path, "\"robots\" must be an object {NAME: {\"urdf\": FILE, ...}} of at least one robot");
  for (const char* key : {"urdf", "gait", "ceiling", "threshold"})
    if (j.contains(key))
      fail(path, std::string("'") + key + "' belongs in each robot's entry of \"robots\"");
  for (auto it = robots.begin(); it != robots.end(); ++it) {
    const std::string where = path + ": robots." + it.key();
    if (!goodRobotName(it.key()))
      fail(path, "robots: bad robot name '" + it.key() +
                     "' (it names a folder: letters, digits, '_', '-', '.', not first)");
    const json& entry = it.value();
    onlyKeys(where, entry, {"urdf", "gait", "ceiling", "threshold", "env", "robot"});
    if (!entry.contains("urdf") || !entry["urdf"].is_string())
      fail(where, "needs \"urdf\": FILE");
    // the robot's view: the shared keys, its own, its "env" keys over the shared "env"
    json one = j;
    one.erase("robots");
    for (const char* key : {"urdf", "gait", "ceiling", "threshold", "robot"})
      if (entry.contains(key)) one[key] = entry[key];
    if (entry.contains("env")) {
      if (!entry["env"].is_object()) fail(where, "env must be a JSON object");
      if (!one.contains("env")) one["env"] = json::object();
      if (!one["env"].is_object()) fail(path, "env must be a JSON object");
      for (auto e = entry["env"].begin(); e != entry["env"].end(); ++e) one["env"][e.key()] = e.value();
    }
    const std::string name = path + " (robot " + it.key() + ")";
    try {
      s.configs.push_back(configFromJson(path, in, one, name));
    } catch (const std::invalid_argument& e) {
      // "PATH[:LINE]: problem" and "NAME: problem" -> "PATH[:LINE]: robots.NAME: problem"
      std::string m = e.what();
      if (m.compare(0, name.size(), name) == 0) m = path + m.substr(name.size());
      const std::size_t colon = m.compare(0, path.size(), path) == 0 ? m.find(": ", path.size())
                                                                     : std::string::npos;
      throw std::invalid_argument(colon == std::string::npos
                                      ? where + ": " + m
                                      : m.substr(0, colon + 2) + "robots." + it.key() + ": " +
                                            m.substr(colon + 2));
    }
    s.robots.push_back(it.key());
  }
  return s;
}

ExperimentConfig loadExperimentConfig(const std::string& path) {
  ExperimentSuite s = loadExperimentSuite(path);
  if (!s.robots.empty())
    fail(path, "runs " + std::to_string(s.robots.size()) +
                   " robots (\"robots\"): one experiment per robot, loaded by loadExperimentSuite");
  return std::move(s.configs.front());
}

}  // namespace crawler::experiment
