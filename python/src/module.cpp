// crawler._crawler: the C++ side of the Python module (python/crawler/__init__.py wraps it).
//
// Environment: _CrawlerEnv holds a CrawlerEnv; step() returns Gymnasium's 5-tuple directly.
// Learning: train() runs one learner for a budget (the GIL released) and returns a TrainResult
// with the curve and the best policy as numpy arrays. Policies: Policy, load_policy(),
// Policy.save() and TrainResult.save_policy() read and write policy.json (crawler::io, the
// format of `crawler train`). Rendering: Renderer.render() returns an H x W x 3 uint8 array
// that owns the rendered image (no copy); write_png(), write_gif().
//
// Bad input raises ValueError (or TypeError for unknown keyword options) with the one-line
// message the C++ code gives; numbers follow core/number_text's rule with the flags' ranges.
// A train in which most episodes fault raises PhysicsFault (learn/fault_rule.hpp). An env and a
// renderer serialise their calls on a mutex each (they release the GIL).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "crawler/core/input_file.hpp"
#include "crawler/core/number_text.hpp"
#include "crawler/core/output_folder.hpp"
#include "crawler/core/random.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/toy_env.hpp"
#include "crawler/io/policy_file.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/io/training_run.hpp"
#include "crawler/learn/checkpoint.hpp"
#include "crawler/learn/curve.hpp"
#include "crawler/learn/fault_rule.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/policy/periodic_gaussian.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/render/gif_io.hpp"
#include "crawler/render/png_io.hpp"
#include "crawler/render/renderer.hpp"
#include "crawler/robot/robot_model.hpp"

namespace py = pybind11;
using namespace crawler;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Eigen::VectorXd toVector(const py::handle& h, const char* what) {
  Array a;
  try {
    a = py::cast<Array>(h);
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(what) + ": not an array of numbers");
  } catch (const py::error_already_set&) {  // numpy's conversion failed ("ab")
    throw py::value_error(std::string(what) + ": not an array of numbers");
  }
  if (a.ndim() > 1) throw py::value_error(std::string(what) + ": expected a 1-D array");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}

py::array_t<double> toArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

// ---- numbers -----------------------------------------------------------------------------

// A Python number as its source typed it (core/number_text.hpp, the rule of the flags): an int
// (or a numpy integer) is an Integer, a float a Real, so an integer keyword refuses 1e3 and 2.0
// as a flag refuses "1e3"; a bool (Python's or numpy's) is no number (True would be 1).
core::SourceNumber sourceNumber(const std::string& key, const py::handle& v) {
  const std::string type = py::str(py::type::handle_of(v).attr("__name__"));
  if (py::isinstance<py::bool_>(v) || type == "bool_" || type == "bool")
    throw std::invalid_argument(key + " must be a number, not a bool");
  if (py::isinstance<py::float_>(v)) {
    core::SourceNumber n = core::SourceNumber::realNumber(v.cast<double>());
    n.text = py::repr(v);  // "1000.0", not "1000": the message shows what was written
    return n;
  }
  if (PyIndex_Check(v.ptr())) {
    PyObject* i = PyNumber_Index(v.ptr());
    if (i) return core::numberFromText(key, py::str(py::reinterpret_steal<py::object>(i)));
    PyErr_Clear();
  }
  throw std::invalid_argument(key + " must be a number, not " + type);
}

// `where: KEY must be in [MIN, MAX], not 'V'` as a ValueError: the integer keywords.
std::int64_t wholeArg(const std::string& where, const std::string& key, const py::handle& v,
                      std::int64_t min, std::int64_t max) {
  try {
    return core::wholeNumber(key, sourceNumber(key, v), min, max);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(where + ": " + e.what());
  }
}

// The same for a seed: any 64-bit value (`crawler train --seed`).
std::uint64_t seedArg(const std::string& where, const py::handle& v) {
  try {
    return core::unsignedNumber("seed", sourceNumber("seed", v));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(where + ": " + e.what());
  }
}

// A decision index t (Policy.mean, Policy.sample): 0 at reset.
int stepArg(const std::string& where, const py::handle& v) {
  return static_cast<int>(wholeArg(where, "t", v, 0, std::numeric_limits<int>::max()));
}

// Serialises the calls on one object whose methods release the GIL: two Python threads in
// rollout() (or step() beside it) of one env would otherwise run one Bullet world at once (a
// double free, "pure virtual method called"). The mutex is taken with the GIL released when it
// is busy: its holder may be waiting for the GIL (after releasing it for its work), so waiting
// for the mutex with the GIL held could deadlock. The GIL is held again on return.
class Serial {
 public:
  explicit Serial(std::mutex& m) : lock_(m, std::try_to_lock) {
    if (lock_.owns_lock()) return;
    py::gil_scoped_release release;
    lock_.lock();
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

// ---- environment -------------------------------------------------------------------------

// The field named `key` of `fields`, or nullptr (assignField then names the unknown key).
const core::Field* findField(const std::vector<core::Field>& fields, const std::string& key) {
  for (const core::Field& f : fields)
    if (key == f.spec.name) return &f;
  return nullptr;
}

// A Python value as a field value (core/fields.hpp): int, float or str. Python's ints have no
// bound, so an int is read by the number rule with the field's range (an int field's within an
// int): 2**40 is refused naming the range, not by pybind11's cast error.
core::FieldValue fieldValue(const std::string& where, const std::string& key, py::handle v,
                            const core::Field* field) {
  if (py::isinstance<py::bool_>(v))
    throw py::type_error(where + ": " + key + " must be a number or text, not a bool");
  if (py::isinstance<py::int_>(v)) {
    try {
      const core::SourceNumber n = sourceNumber(key, v);
      if (field && std::holds_alternative<double>(field->value))
        return core::realNumber(key, n, field->spec.min, field->spec.max);
      constexpr double kLow = std::numeric_limits<int>::min(),
                       kHigh = std::numeric_limits<int>::max();
      const bool ranged = field && std::holds_alternative<int>(field->value);
      return static_cast<int>(core::wholeNumber(
          key, n, static_cast<std::int64_t>(ranged ? std::max(field->spec.min, kLow) : kLow),
          static_cast<std::int64_t>(ranged ? std::min(field->spec.max, kHigh) : kHigh)));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(where + ": " + e.what());
    }
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  throw py::type_error(where + ": " + key + " must be a number or text");
}

// The keyword options of CrawlerEnv: the fields of CrawlerEnvConfig, by name.
env::CrawlerEnvConfig envConfig(const py::dict& kw) {
  env::CrawlerEnvConfig c;
  for (const auto& item : kw) {
    const std::string key = py::cast<std::string>(item.first);
    const std::vector<core::Field> fields = core::listFields(c);
    std::string names;
    for (const core::Field& f : fields)
      names += (names.empty() ? "" : ", ") + std::string(f.spec.name);
    const core::Field* field = findField(fields, key);
    if (!field)
      throw py::type_error("CrawlerEnv: unknown option '" + key + "' (known: " + names + ")");
    try {
      core::assignField(c, key, fieldValue("CrawlerEnv", key, item.second, field));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("CrawlerEnv: ") + e.what());
    }
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  return c;
}

// The robot keywords (package_paths, fixed_base, touch_links): how the URDF is loaded, as
// `crawler train`'s --package-path, --fixed-base / --floating-base and --touch-link.
io::RobotSpec robotSpec(const py::dict& kw) {
  io::RobotSpec spec;
  for (const auto& [key, value] : kw) {
    const std::string name = py::str(key);
    if (value.is_none()) continue;
    try {
      if (name == "package_paths") {
        for (const auto& p : value.cast<std::vector<std::string>>())
          spec.package_paths.push_back(std::filesystem::absolute(p).lexically_normal().string());
      } else if (name == "touch_links") {
        spec.touch_links = value.cast<std::vector<std::string>>();
      } else if (name == "fixed_base") {
        if (!py::isinstance<py::bool_>(value)) throw py::value_error("fixed_base must be True, False or None");
        spec.fixed_base = value.cast<bool>();
      } else {
        throw py::value_error("unknown robot option '" + name + "'");
      }
    } catch (const py::cast_error&) {
      throw py::value_error(name + " must be a list of strings");
    }
  }
  return spec;
}

std::shared_ptr<const robot::RobotModel> loadModel(const std::string& urdf,
                                                   const io::RobotSpec& spec = {}) {
  try {
    return std::make_shared<const robot::RobotModel>(
        robot::loadUrdfFile(urdf, io::loadOptionsOf(spec)));
  } catch (const std::exception& e) {
    throw py::value_error(e.what());
  }
}

// Every call holds the env's mutex (Serial): rollout() runs without the GIL.
class PyEnv {
 public:
  PyEnv(const std::string& urdf, const py::dict& config, const py::dict& robot,
        const py::object& max_episode_steps)
      : urdf_(urdf),
        max_episode_steps_(episodeLimit(max_episode_steps)),
        model_(loadModel(urdf, robotSpec(robot))) {
    try {
      env_ = std::make_unique<env::CrawlerEnv>(model_, envConfig(config));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }

  // seed None is 0: the env is deterministic, the seed changes nothing (Gymnasium's reset(seed=)).
  py::array_t<double> reset(const py::object& seed_arg) {
    const std::uint64_t seed = seed_arg.is_none() ? 0 : seedArg("CrawlerEnv.reset", seed_arg);
    Serial serial(mutex_);
    reset_ = true;
    return toArray(env_->reset(seed));
  }

  py::tuple step(const py::handle& action) {
    Serial serial(mutex_);
    if (!reset_) throw py::value_error("CrawlerEnv.step: call reset() first");
    const Eigen::VectorXd a = toVector(action, "CrawlerEnv.step: action");
    env::StepResult r;
    try {
      r = env_->step(a);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
    const bool terminated = r.end == env::StepEnd::Fault;
    if (terminated) reset_ = false;
    py::dict info;
    info["end"] = env::toString(r.end);
    info["sim_seconds"] = r.sim_seconds;
    info["substeps"] = r.substeps;
    info["sim_time"] = env_->simTime();
    return py::make_tuple(toArray(r.observation), r.reward, terminated, false, info);
  }

  // The same steps in one C++ loop: rewards (n), for the benchmark against Python's loop.
  py::array_t<double> rollout(const py::array_t<double, py::array::c_style | py::array::forcecast>& actions,
                              const py::object& seed_arg) {
    const std::uint64_t seed = seedArg("CrawlerEnv.rollout", seed_arg);
    const int J = model_->actionSize();
    if (actions.ndim() != 2 || actions.shape(1) != J)
      throw py::value_error("CrawlerEnv.rollout: actions must be (n, " + std::to_string(J) + ")");
    const auto n = actions.shape(0);
    py::array_t<double> rewards(n);
    const double* a = actions.data();
    double* out = rewards.mutable_data();
    Serial serial(mutex_);
    {
      py::gil_scoped_release release;
      env_->reset(seed);
      for (py::ssize_t i = 0; i < n; ++i) {
        const env::StepResult r = env_->step(Eigen::Map<const Eigen::VectorXd>(a + i * J, J));
        out[i] = r.reward;
        if (r.end == env::StepEnd::Fault) env_->reset(seed);
      }
    }
    reset_ = true;
    return rewards;
  }

  // f(env) with the env's mutex held: the read-only properties (state another thread's
  // rollout() may be changing).
  template <class F>
  auto read(F f) {
    Serial serial(mutex_);
    return f(static_cast<const env::CrawlerEnv&>(*env_));
  }
  const robot::RobotModel& model() const { return *model_; }
  const std::string& urdf() const { return urdf_; }
  std::optional<int> maxEpisodeSteps() const { return max_episode_steps_; }

 private:
  // None (no truncation) or [1, learn::kMaxEpisodeSteps], as the flags' episode lengths.
  static std::optional<int> episodeLimit(const py::object& v) {
    if (v.is_none()) return std::nullopt;
    return static_cast<int>(
        wholeArg("CrawlerEnv", "max_episode_steps", v, 1, learn::kMaxEpisodeSteps));
  }

  std::string urdf_;
  std::optional<int> max_episode_steps_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::unique_ptr<env::CrawlerEnv> env_;
  bool reset_ = false;
  std::mutex mutex_;
};

// A property of the env, read with its mutex held.
template <class F>
auto envRead(F f) {
  return [f](PyEnv& e) { return e.read(f); };
}

// ---- policies ----------------------------------------------------------------------------

struct PyPolicy {
  std::shared_ptr<const policy::Policy> policy;  // of any class of the registry
  std::string urdf;  // the robot it was trained on, as recorded ("" when unknown)

  static const policy::PolicyClass& classNamed(const std::string& name) {
    try {
      return policy::findPolicyClass(name);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("Policy: ") + e.what());
    }
  }
  static PyPolicy of(const policy::PolicyShape& shape, Eigen::VectorXd theta, std::string urdf) {
    try {
      return PyPolicy{std::shared_ptr<const policy::Policy>(shape.make(std::move(theta))),
                      std::move(urdf)};
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }
  static PyPolicy make(const py::object& observation_size_arg, const py::object& action_size_arg,
                       const py::object& parameters, const std::string& policy_class) {
    const auto observation_size =
        static_cast<int>(wholeArg("Policy", "observation_size", observation_size_arg, 1, 100000));
    const auto action_size =
        static_cast<int>(wholeArg("Policy", "action_size", action_size_arg, 1, 100000));
    const policy::PolicyShape shape{observation_size, action_size, &classNamed(policy_class)};
    Eigen::VectorXd theta = parameters.is_none()
                                ? Eigen::VectorXd::Zero(shape.parameterCount())
                                : toVector(parameters, "Policy: parameters");
    return of(shape, std::move(theta), "");
  }
  // sigma per action dimension (both shipped classes have a state-independent one)
  Eigen::VectorXd stddev() const {
    if (const auto* g = dynamic_cast<const policy::SigmoidGaussianPolicy*>(policy.get()))
      return g->stddev();
    if (const auto* p = dynamic_cast<const policy::PeriodicGaussianPolicy*>(policy.get()))
      return p->stddev();
    throw py::value_error("Policy.stddev: not defined for this class");
  }
};

PyPolicy loadPolicy(const std::string& path) {
  io::PolicyFile f;
  try {
    f = io::loadPolicyFile(path);
  } catch (const std::exception& e) {
    throw py::value_error(e.what());
  }
  return PyPolicy::of(f.shape, f.theta, f.urdf);
}

void savePolicy(const PyPolicy& p, const std::string& path, const std::string& urdf) {
  io::PolicyFile f;
  f.shape = p.policy->shape();
  f.theta = p.policy->parameters();
  f.urdf = urdf.empty() ? p.urdf : urdf;
  try {
    io::writePolicyFile(path, f);
  } catch (const std::exception& e) {
    throw py::value_error(path + ": " + e.what());
  }
}

// ---- learning ----------------------------------------------------------------------------

struct TrainResult {
  std::unique_ptr<learn::Learner> learner;
  std::string urdf, env_description;
  std::optional<nlohmann::ordered_json> env_config;  // the env's settings (URDF runs)
  io::RobotSpec robot;                               // how the URDF was loaded
  std::string out;                                   // the run's folder ("" when none)
};

py::dict curveOf(const learn::Learner& l) {
  const auto& rs = l.records();
  const auto n = static_cast<py::ssize_t>(rs.size());
  auto column = [&](auto get) {
    py::array_t<double> a(n);
    for (py::ssize_t i = 0; i < n; ++i) a.mutable_data()[i] = get(rs[static_cast<std::size_t>(i)]);
    return a;
  };
  py::dict d;
  d["env_steps"] = column([](const learn::Record& r) { return static_cast<double>(r.env_steps); });
  d["eval_mean"] = column([](const learn::Record& r) { return r.eval_mean; });
  d["eval_std"] = column([](const learn::Record& r) { return r.eval_std; });
  d["eval_env_steps"] = column([](const learn::Record& r) { return static_cast<double>(r.eval_env_steps); });
  d["iteration"] = column([](const learn::Record& r) { return static_cast<double>(r.iteration); });
  d["best_value"] = column([](const learn::Record& r) { return r.best_value; });
  d["population_mean"] = column([](const learn::Record& r) { return r.population_mean; });
  d["ess_mean"] = column([](const learn::Record& r) { return r.ess_mean; });
  d["ess_min"] = column([](const learn::Record& r) { return r.ess_min; });
  d["experience"] =
      column([](const learn::Record& r) { return static_cast<double>(r.experience); });
  d["guard_excluded"] =
      column([](const learn::Record& r) { return static_cast<double>(r.guard_excluded); });
  d["episodes"] = column([](const learn::Record& r) { return static_cast<double>(r.episodes); });
  d["faulted_episodes"] =
      column([](const learn::Record& r) { return static_cast<double>(r.faulted_episodes); });
  d["eval_faulted"] =
      column([](const learn::Record& r) { return static_cast<double>(r.eval_faulted); });
  return d;
}

// The numbers are Python objects, checked first with the ranges of `crawler train`'s flags.
std::shared_ptr<TrainResult> train(const std::string& method, const py::object& steps_arg,
                                   const py::object& seed_arg, const std::string& urdf, bool toy,
                                   const py::dict& settings, const py::object& eval_every,
                                   const py::object& eval_episodes, const py::object& eval_steps,
                                   const py::dict& env_config, const py::object& threads_arg,
                                   const py::dict& robot, const std::string& policy_class,
                                   const std::string& out, bool resume, bool force,
                                   const py::object& progress) {
  const auto steps =
      static_cast<std::uint64_t>(wholeArg("train", "steps", steps_arg, 1, learn::kMaxBudgetSteps));
  const std::uint64_t seed = seedArg("train", seed_arg);
  const int threads = static_cast<int>(wholeArg("train", "threads", threads_arg, 1, 1024));
  learn::EvalConfig eval;
  eval.every = static_cast<std::uint64_t>(
      wholeArg("train", "eval_every", eval_every, 1, learn::kMaxBudgetSteps));
  eval.episodes = static_cast<int>(
      wholeArg("train", "eval_episodes", eval_episodes, 1, learn::kMaxEvalEpisodes));
  eval.episode_steps =
      static_cast<int>(wholeArg("train", "eval_steps", eval_steps, 1, learn::kMaxEpisodeSteps));
  const io::RobotSpec spec = robotSpec(robot);
  if (toy == !urdf.empty())
    throw py::value_error(toy ? "train: toy=True and urdf exclude each other"
                              : "train: give urdf=PATH (or toy=True)");
  std::unique_ptr<learn::LearnerConfig> config;
  try {
    config = std::make_unique<learn::LearnerConfig>(method);
    // the method's settings by name (learn/settings.hpp): population=30, sga_rate=0.01, ...
    for (const auto& [key, value] : settings) {
      const std::string name = py::str(key);
      const std::vector<core::Field> fields = core::listFields(config->settings());
      config->set(name, fieldValue("train", name, value, findField(fields, name)));
    }
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("train: ") + e.what());
  }
  learn::LearnerConfig& c = *config;
  c.eval = eval;
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  // one env per worker thread, all of one kind (the model is shared, read-only)
  env::EnvFactory makeEnv = [] { return std::make_unique<env::ToyCrawlerEnv>(); };
  const env::CrawlerEnvConfig ec = envConfig(env_config);
  if (!toy) {
    makeEnv = [model = loadModel(urdf, spec), ec] {
      return std::make_unique<env::CrawlerEnv>(model, ec);
    };
  }
  const std::unique_ptr<env::Env> e = makeEnv();
  learn::EnvPool pool(*e, makeEnv, threads);
  const policy::PolicyShape shape{e->spaces().observation.size(), e->spaces().action.size(),
                                  &PyPolicy::classNamed(policy_class)};
  io::RunSubject subject;
  // by absolute path, as `crawler train` records it: the policy file works from any folder
  subject.urdf = toy ? "(toy)" : std::filesystem::absolute(urdf).lexically_normal().string();
  subject.env_description = e->describe();
  if (!toy) {
    subject.env_config = io::fieldsToJson(ec);
    subject.robot = spec;
  }
  // The run (io::TrainingRun, as `crawler train`'s): with out=, a folder with the program's
  // output-folder policy (a manifest, a lock, resume=True / force=True) holding checkpoint.bin,
  // curve.csv and policy.json, saved at every record and whenever the run stops.
  io::RunNames names;
  names.name = [env_keys = subject.env_config](const std::string& key) -> std::string {
    if (key == "robot") return "robot keywords (package_paths, fixed_base, touch_links)";
    if (env_keys && env_keys->contains(key)) return "env_config['" + key + "']";
    return key;  // steps, seed, method, eval_every, a method's setting: the keyword itself
  };
  names.again = "pass the arguments of the original run";
  if (resume && out.empty()) throw py::value_error("train: resume=True needs out=FOLDER");
  if (force && out.empty()) throw py::value_error("train: force=True needs out=FOLDER");
  struct Folder {  // the claim on out=, completed and let go whatever happens
    bool held = false;
    ~Folder() {
      if (!held) return;
      core::completeOutputFolder();
      core::releaseOutputFolder();
    }
  } folder;
  std::optional<io::TrainingRun> run;
  try {
    if (!resume) io::TrainingRun::checkBudget(c, steps, names);
    if (!out.empty()) {
      std::vector<std::pair<std::string, std::string>> inputs;
      if (!toy) inputs.emplace_back("urdf", urdf);
      core::prepareOutputFolder(out, "train", true, resume, force, inputs,
                                core::FolderNames{"out=", "resume=True", "force=True"});
      folder.held = true;
    }
    if (resume)
      run.emplace(io::TrainingRun::resume(out, c, shape, seed, steps, subject, names));
    else
      run.emplace(io::TrainingRun::start(out, c, shape, seed, steps, subject, names));
  } catch (const std::invalid_argument& err) {
    throw py::value_error(std::string("train: ") + err.what());
  }
  // Asked after every iteration: Ctrl-C (Python's handler runs in PyErr_CheckSignals, with the
  // GIL, in the main thread only, so other threads never take the GIL for it; at most every
  // 0.1 s, as a toy iteration takes microseconds) and the progress callback, at every record,
  // with the GIL; an exception it raises stops the run (saved) and comes back to the caller.
  const py::module_ threading = py::module_::import("threading");
  const bool main_thread = threading.attr("main_thread")().is(threading.attr("current_thread")());
  bool stop = false;
  auto last_check = std::chrono::steady_clock::now();
  std::optional<py::error_already_set> raised;
  io::TrainingRun::End end = io::TrainingRun::End::Budget;
  {
    py::gil_scoped_release release;
    end = run->run(
        pool, steps,
        [&](const learn::Record& r) {
          if (progress.is_none() || stop) return;
          py::gil_scoped_acquire gil;
          try {
            py::dict d;
            d["env_steps"] = r.env_steps;
            d["budget"] = steps;
            d["iteration"] = r.iteration;
            d["eval_mean"] = r.eval_mean;
            d["eval_std"] = r.eval_std;
            d["best_value"] = r.best_value;
            d["ess_mean"] = r.ess_mean;
            d["faulted_episodes"] = r.faulted_episodes;
            progress(d);
          } catch (py::error_already_set& err) {
            raised.emplace(std::move(err));
            stop = true;
          }
        },
        [&](const learn::Learner&) {
          if (stop) return false;
          const auto now = std::chrono::steady_clock::now();
          if (main_thread && now - last_check >= std::chrono::milliseconds(100)) {
            last_check = now;
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {  // the handler's exception (KeyboardInterrupt) is set
              raised.emplace();
              stop = true;
            }
          }
          return !stop;
        });
  }
  if (raised) throw std::move(*raised);  // saved first when out= was given
  if (end == io::TrainingRun::End::Faults)
    throw learn::PhysicsFault(run->faultMessage(e->lastFault()));
  auto result = std::make_shared<TrainResult>();
  result->urdf = subject.urdf;
  result->env_description = subject.env_description;
  result->env_config = subject.env_config;
  result->robot = spec;
  result->out = out;
  result->learner = std::move(*run).takeLearner();
  return result;
}

// ---- rendering ---------------------------------------------------------------------------

// An H x W x 3 uint8 array that owns `img` (no copy of the pixels).
py::array frameArray(render::Image&& img) {
  auto* owned = new render::Image(std::move(img));
  py::capsule base(owned, [](void* p) { delete static_cast<render::Image*>(p); });
  const std::vector<py::ssize_t> shape{owned->height, owned->width, 3},
      strides{static_cast<py::ssize_t>(owned->rowBytes()), 3, 1};
  return py::array_t<std::uint8_t>(shape, strides, owned->rgb.data(), base);
}

render::Image imageOf(const py::handle& frame) {
  if (!py::isinstance<py::array>(frame)) throw py::value_error("frame: not a numpy array");
  const auto any = py::reinterpret_borrow<py::array>(frame);
  if (!any.dtype().is(py::dtype::of<std::uint8_t>()))
    throw py::value_error("frame: expected dtype uint8, not " + py::cast<std::string>(py::str(any.dtype())));
  const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(frame);
  if (!a || a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) < 1 || a.shape(1) < 1)
    throw py::value_error("frame: expected an H x W x 3 uint8 array");
  render::Image img(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  std::copy(a.data(), a.data() + a.size(), img.rgb.data());
  return img;
}

// Every call holds the renderer's mutex (Serial): render() runs without the GIL. render() then
// reads the env's poses under the env's mutex (always in this order: renderer, then env).
class PyRenderer {
 public:
  PyRenderer(PyEnv& env, int width, int height, int samples, bool follow)
      : model_(env.model()), follow_(follow) {
    render::RenderOptions o;
    o.width = width;
    o.height = height;
    o.samples = samples;
    try {
      renderer_ = std::make_unique<render::Renderer>(model_, o);
    } catch (const std::exception& e) {
      throw py::value_error(e.what());
    }
  }
  py::array render(PyEnv& env) {
    if (&env.model() != &model_)
      throw py::value_error("Renderer.render: env is not the one this renderer was made for");
    Serial serial(mutex_);
    const render::LinkPoses poses =
        env.read([](const env::CrawlerEnv& e) { return e.linkPoses(); });
    if (!camera_) {
      render::Camera base;
      if (!follow_) base.mode = render::Camera::Mode::Fixed;
      camera_ = render::frameRobot(model_, poses, base, follow_ ? 0.9 : 1.5);
    }
    render::Image img;
    {
      py::gil_scoped_release release;
      img = renderer_->render(poses, *camera_);
    }
    return frameArray(std::move(img));
  }
  void resetCamera() {
    Serial serial(mutex_);
    camera_.reset();
  }

 private:
  const robot::RobotModel& model_;
  bool follow_;
  std::unique_ptr<render::Renderer> renderer_;
  std::optional<render::Camera> camera_;
  std::mutex mutex_;
};

}  // namespace

PYBIND11_MODULE(_crawler, m) {
  m.doc() = "crawler: a URDF robot in Bullet, policy learning by GA with importance sampling";
  // crawler.PhysicsFault (a RuntimeError): the fault rule stopped a train (learn/fault_rule.hpp)
  py::register_exception<learn::PhysicsFault>(m, "PhysicsFault", PyExc_RuntimeError);

  py::class_<PyEnv>(m, "_CrawlerEnv")
      .def(py::init<const std::string&, const py::dict&, const py::dict&, const py::object&>(),
           py::arg("urdf"), py::arg("config"), py::arg("robot") = py::dict(),
           py::arg("max_episode_steps") = py::none())
      .def("reset", &PyEnv::reset, py::arg("seed"))
      .def("step", &PyEnv::step, py::arg("action"))
      .def("rollout", &PyEnv::rollout, py::arg("actions"), py::arg("seed") = 0)
      .def_property_readonly("observation_low", envRead([](const env::CrawlerEnv& x) { return toArray(x.spaces().observation.low); }))
      .def_property_readonly("observation_high", envRead([](const env::CrawlerEnv& x) { return toArray(x.spaces().observation.high); }))
      .def_property_readonly("action_low", envRead([](const env::CrawlerEnv& x) { return toArray(x.spaces().action.low); }))
      .def_property_readonly("action_high", envRead([](const env::CrawlerEnv& x) { return toArray(x.spaces().action.high); }))
      .def_property_readonly("urdf", &PyEnv::urdf)
      .def_property_readonly("max_episode_steps", &PyEnv::maxEpisodeSteps)
      .def("describe", envRead([](const env::CrawlerEnv& x) { return x.describe(); }))
      .def_property_readonly("reward_unit", envRead([](const env::CrawlerEnv& x) { return x.rewardUnit(); }))
      .def_property_readonly("sim_time", envRead([](const env::CrawlerEnv& x) { return x.simTime(); }))
      .def_property_readonly("body_position", envRead([](const env::CrawlerEnv& x) { return toArray(x.bodyPosition()); }))
      .def_property_readonly("joint_positions", envRead([](const env::CrawlerEnv& x) { return toArray(x.jointPositions()); }))
      .def_property_readonly("total_steps", envRead([](const env::CrawlerEnv& x) { return x.totalSteps(); }))
      .def_property_readonly("total_substeps", envRead([](const env::CrawlerEnv& x) { return x.totalSubsteps(); }));

  py::class_<PyPolicy>(m, "Policy",
                       "A stochastic policy of a class of the registry (policy_class): the "
                       "paper's sigmoid-gaussian, mu = sigmoid(W (x, 1-x)), sigma = sigmoid(.) + "
                       "0.1, or periodic-gaussian, a two-harmonic cycle in the decision index t "
                       "plus touch feedback; actions truncated to [0,1]. t is the decision's "
                       "index in its episode (0 at reset); the sigmoid-gaussian ignores it")
      .def(py::init(&PyPolicy::make), py::arg("observation_size"), py::arg("action_size"),
           py::arg("parameters") = py::none(), py::arg("policy_class") = "sigmoid-gaussian")
      .def_property_readonly("policy_class", [](const PyPolicy& p) { return std::string(p.policy->shape().policy_class->name()); })
      .def_property_readonly("observation_size", [](const PyPolicy& p) { return p.policy->shape().observation_size; })
      .def_property_readonly("action_size", [](const PyPolicy& p) { return p.policy->shape().action_size; })
      .def_property_readonly("parameters", [](const PyPolicy& p) { return toArray(p.policy->parameters()); })
      .def_property_readonly("stddev", [](const PyPolicy& p) { return toArray(p.stddev()); })
      .def_readonly("urdf", &PyPolicy::urdf)
      .def("mean", [](const PyPolicy& p, const py::handle& x, const py::object& t) {
             const Eigen::VectorXd v = toVector(x, "Policy.mean: observation");
             if (v.size() != p.policy->shape().observation_size)
               throw py::value_error("Policy.mean: observation size " + std::to_string(v.size()) +
                                     " != " + std::to_string(p.policy->shape().observation_size));
             return toArray(p.policy->meanAt(v, stepArg("Policy.mean", t)));
           }, py::arg("observation"), py::arg("t") = 0)
      .def("sample", [](const PyPolicy& p, const py::handle& x, const py::object& seed,
                        const py::object& t) {
             core::Rng rng(seedArg("Policy.sample", seed));
             const Eigen::VectorXd v = toVector(x, "Policy.sample: observation");
             if (v.size() != p.policy->shape().observation_size)
               throw py::value_error("Policy.sample: observation size " + std::to_string(v.size()) +
                                     " != " + std::to_string(p.policy->shape().observation_size));
             return toArray(p.policy->sampleAt(v, stepArg("Policy.sample", t), rng));
           }, py::arg("observation"), py::arg("seed"), py::arg("t") = 0)
      .def("save", &savePolicy, py::arg("path"), py::arg("urdf") = "",
           "Writes policy.json in the format of `crawler train` (read by crawler eval/render)");
  m.def("load_policy", &loadPolicy, py::arg("path"), "Reads a policy.json (crawler train's format)");

  py::class_<TrainResult, std::shared_ptr<TrainResult>>(m, "TrainResult")
      .def_property_readonly("curve", [](const TrainResult& r) { return curveOf(*r.learner); },
                             "dict of numpy arrays, one per curve.csv column")
      .def_property_readonly("best_parameters", [](const TrainResult& r) { return toArray(r.learner->bestParameters()); })
      .def_property_readonly("best_value", [](const TrainResult& r) { return r.learner->bestValue(); })
      .def_property_readonly("env_steps", [](const TrainResult& r) { return r.learner->envSteps(); })
      .def_property_readonly("eval_env_steps", [](const TrainResult& r) { return r.learner->evalSteps(); })
      .def_property_readonly("iterations", [](const TrainResult& r) { return r.learner->iterations(); })
      .def_property_readonly("method", [](const TrainResult& r) { return r.learner->config().method(); })
      .def_property_readonly("seed", [](const TrainResult& r) { return r.learner->seed(); })
      .def_property_readonly("out", [](const TrainResult& r) -> py::object {
        if (r.out.empty()) return py::none();
        return py::str(r.out);
      }, "the run's folder (out=), or None")
      .def_property_readonly("policy", [](const TrainResult& r) {
             return PyPolicy::of(r.learner->shape(), r.learner->bestParameters(), r.urdf);
           })
      .def("curve_csv", [](const TrainResult& r) {
             std::ostringstream s;
             learn::writeCurveCsv(s, r.learner->records());
             return s.str();
           }, "the curve as `crawler train` writes curve.csv")
      .def("save_policy", [](const TrainResult& r, const std::string& path) {
             try {
               io::PolicyFile pf = io::policyFileOf(*r.learner, r.urdf, r.env_description);
               if (r.env_config) {  // as `crawler train` records a URDF run
                 pf.robot = r.robot;
                 pf.env_config = r.env_config;
               }
               io::writePolicyFile(path, pf, r.learner.get());
             } catch (const std::exception& e) {
               throw py::value_error(path + ": " + e.what());
             }
           }, py::arg("path"), "policy.json exactly as `crawler train` writes it");
  m.def("_train", &train, py::arg("method"), py::arg("steps"), py::arg("seed"), py::arg("urdf"),
        py::arg("toy"), py::arg("settings"), py::arg("eval_every"), py::arg("eval_episodes"),
        py::arg("eval_steps"), py::arg("env_config"), py::arg("threads"),
        py::arg("robot") = py::dict(), py::arg("policy_class") = "sigmoid-gaussian",
        py::arg("out") = "", py::arg("resume") = false, py::arg("force") = false,
        py::arg("progress") = py::none());
  m.def("_methods", [] { return learn::methodNames(); }, "the learning methods' names");
  m.def(
      "_method_settings",
      [](const std::string& method) {
        py::dict d;
        try {
          for (const core::Field& s : core::listFields(*learn::findMethod(method).defaults()))
            std::visit([&](const auto& v) { d[py::str(s.spec.name)] = v; }, s.value);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        return d;
      },
      py::arg("method"), "a method's settings and their defaults");

  py::class_<PyRenderer>(m, "_Renderer")
      .def(py::init([](PyEnv& env, const py::object& width, const py::object& height,
                       const py::object& samples, bool follow) {
             // the number rule and the ranges of `crawler render --width/--height/--samples`
             return std::make_unique<PyRenderer>(
                 env, static_cast<int>(wholeArg("Renderer", "width", width, 16, 8192)),
                 static_cast<int>(wholeArg("Renderer", "height", height, 16, 8192)),
                 static_cast<int>(wholeArg("Renderer", "samples", samples, 1, 16)), follow);
           }),
           py::arg("env"), py::arg("width"), py::arg("height"), py::arg("samples"),
           py::arg("follow"), py::keep_alive<1, 2>())  // the renderer draws the env's model
      .def("render", &PyRenderer::render, py::arg("env"))
      .def("reset_camera", &PyRenderer::resetCamera);
  m.def("write_png", [](const std::string& path, const py::handle& frame) {
          const render::Image img = imageOf(frame);
          try {
            render::writePng(path, img);
          } catch (const std::exception& e) {
            throw py::value_error(e.what());
          }
        }, py::arg("path"), py::arg("frame"), "Writes an H x W x 3 uint8 array as a PNG");
  m.def("read_png", [](const std::string& path) {
          try {
            return frameArray(render::readPng(path));
          } catch (const std::exception& e) {
            throw py::value_error(e.what());
          }
        }, py::arg("path"));
  m.def("write_gif", [](const std::string& path, const py::sequence& frames, double fps) {
          std::vector<render::Image> imgs;
          for (const py::handle& f : frames) imgs.push_back(imageOf(f));
          if (imgs.empty()) throw py::value_error(path + ": GIF has no frames");
          for (const auto& i : imgs)
            if (i.width != imgs[0].width || i.height != imgs[0].height)
              throw py::value_error(path + ": frames of different sizes");
          if (!(fps > 0.0 && fps <= render::kMaxGifFps))
            throw py::value_error(path + ": fps must be in (0, 50] (GIF delays are 1/100 s)");
          try {
            render::writeGif(path, imgs, fps);
          } catch (const std::exception& e) {
            throw py::value_error(e.what());
          }
        }, py::arg("path"), py::arg("frames"), py::arg("fps") = 30.0,
        "Writes frames (H x W x 3 uint8 arrays) as a looping animated GIF");
}
