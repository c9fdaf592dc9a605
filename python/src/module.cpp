// crawler._crawler: the C++ side of the Python module (python/crawler/__init__.py wraps it).
//
// Environment: _CrawlerEnv holds a CrawlerEnv and its episode (Episode: truncation at
// max_episode_steps, terminated = physics fault, out-of-box actions clipped or refused, poses
// captured at fixed simulated time for rgb_array_list); step() returns Gymnasium's 5-tuple.
// _VectorEnv holds n of them and steps them at once on a TBB arena, the GIL released, with
// Gymnasium's autoreset; __init__.py adds seeding, spaces, specs, pickling and the infos.
// Learning: train() runs one learner for a budget (the GIL released) and returns a TrainResult
// with the curve and the best policy as numpy arrays. Policies: Policy, load_policy(),
// Policy.save() and TrainResult.save_policy() read and write policy.json (crawler::io, the
// format of `crawler train`). Rendering: Renderer.render() returns an H x W x 3 uint8 array
// that owns the rendered image (no copy); write_png(), write_gif().
//
// Bad input raises ValueError (or TypeError for unknown keyword options) with the one-line
// message the C++ code gives; numbers follow core/number_text's rule with the flags' ranges; a
// file that cannot be written raises OSError (files to read are checked in __init__.py).
// A train in which most episodes fault raises PhysicsFault (learn/fault_rule.hpp). An env and a
// renderer serialise their calls on a mutex each (they release the GIL).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "crawler/core/input_file.hpp"
#include "crawler/core/number_text.hpp"
#include "crawler/core/output_file.hpp"
#include "crawler/core/output_folder.hpp"
#include "crawler/core/random.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/episode.hpp"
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

// `v` as a C-ordered array of doubles, or ValueError(`message`) when it holds no numbers.
Array numberArray(const py::handle& v, const std::string& message) {
  try {
    return py::cast<Array>(v);
  } catch (const py::cast_error&) {
    throw py::value_error(message);
  } catch (const py::error_already_set&) {  // numpy's conversion failed ("ab")
    throw py::value_error(message);
  }
}

Eigen::VectorXd toVector(const py::handle& h, const char* what) {
  const Array a = numberArray(h, std::string(what) + ": not an array of numbers");
  if (a.ndim() > 1) throw py::value_error(std::string(what) + ": expected a 1-D array");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}

py::array_t<double> toArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

// A file that cannot be written: OSError with the C++ message (it names the file and the
// system's reason). Files that cannot be read are checked in __init__.py (_input_file), which
// raises the OSError subclass of the errno (FileNotFoundError, PermissionError, ...).
[[noreturn]] void throwOSError(const std::string& message) {
  PyErr_SetString(PyExc_OSError, message.c_str());
  throw py::error_already_set();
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

// ---- episodes: the rules CrawlerEnv and VectorEnv share ----------------------------------

// How a Python env runs an episode on top of env::CrawlerEnv (which knows no episode length):
//  - truncated: the step that makes `max_steps` decisions since the reset (the paper's M = 20 by
//    default, set in __init__.py), and every later one (Gymnasium's TimeLimit); none if unset;
//  - terminated: the physics faulted (StepEnd::Fault) or the robot fell over (StepEnd::Fell,
//    with max_tilt set; that step's reward is 0). The walking task has no goal state, so
//    nothing else ends an episode early; after either the env refuses to step until a reset;
//  - actions: non-finite or of the wrong size are refused; outside the action box they are
//    clipped into it (clip, the default: the C++ env clamps servo targets to [0, 1] as
//    `crawler train` does; info "clipped" tells when it happened) or refused (ValueError).
struct EpisodeRules {
  std::optional<int> max_steps;
  bool clip = true;
};

// None (no truncation) or [1, learn::kMaxEpisodeSteps], as the flags' episode lengths.
std::optional<int> episodeLimit(const std::string& where, const py::object& v) {
  if (v.is_none()) return std::nullopt;
  return static_cast<int>(wholeArg(where, "max_episode_steps", v, 1, learn::kMaxEpisodeSteps));
}

// An action for the step: its size, finite, and inside `box` unless clipping. Returns whether
// any component is outside the box (it is then clipped by the env). Called with the GIL held,
// before any env steps, so a refused action leaves every env as it was.
bool checkAction(const Eigen::Ref<const Eigen::VectorXd>& a, const env::Box& box,
                 const EpisodeRules& rules, const std::string& where) {
  if (a.size() != box.size())
    throw py::value_error(where + ": action size " + std::to_string(a.size()) + " != " +
                          std::to_string(box.size()));
  bool outside = false;
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    if (!std::isfinite(a[k]))
      throw py::value_error(where + ": non-finite action (component " + std::to_string(k) + ")");
    if (a[k] < box.low[k] || a[k] > box.high[k]) {
      if (!rules.clip)
        throw py::value_error(where + ": action component " + std::to_string(k) + " = " +
                              core::shortestText(a[k]) + " is outside the action space [" +
                              core::shortestText(box.low[k]) + ", " +
                              core::shortestText(box.high[k]) +
                              "] (clip_actions=False refuses it; True clips it)");
      outside = true;
    }
  }
  return outside;
}

// One env and its episode: what a step returns beyond env::StepResult.
struct Episode {
  std::unique_ptr<env::CrawlerEnv> env;
  int steps = 0;            // decisions since the reset
  bool was_reset = false;   // reset() was called once
  bool can_step = false;    // reset and not faulted or fallen since
  // rgb_array_list: the link poses at fixed simulated time (frames_dt apart), since the reset or
  // since they were taken
  double frames_dt = 0.0, next_frame = 0.0;
  std::vector<render::LinkPoses> frames;

  struct Step {
    env::StepResult r;
    bool terminated = false, truncated = false, clipped = false;
    double sim_time = 0.0;
  };

  Eigen::VectorXd reset(std::uint64_t seed) {
    Eigen::VectorXd obs = env->reset(seed);
    afterReset();
    return obs;
  }
  // What follows a reset of `env`, whoever reset it (reset(), or rollout()'s episode loop).
  void afterReset() {
    steps = 0;
    was_reset = can_step = true;
    if (frames_dt > 0.0) {
      frames.clear();
      frames.push_back(env->linkPoses());
      next_frame = frames_dt;
    }
  }
  // Without the GIL: the action was checked (checkAction).
  Step step(const Eigen::Ref<const Eigen::VectorXd>& a, bool clipped, const EpisodeRules& rules) {
    Step s;
    s.r = env->step(a);
    s.clipped = clipped;
    ++steps;
    s.terminated = s.r.end == env::StepEnd::Fault || s.r.end == env::StepEnd::Fell;
    s.truncated = rules.max_steps && steps >= *rules.max_steps;
    if (s.terminated) can_step = false;
    s.sim_time = env->simTime();
    return s;
  }
  void captureFrames(double fps) {
    frames_dt = 1.0 / fps;
    env->setSubstepObserver([this](double t) {
      if (t >= next_frame - 1e-9) {
        frames.push_back(env->linkPoses());
        next_frame += frames_dt;
      }
    });
  }
};

py::dict stepInfo(const Episode::Step& s, const env::CrawlerEnv& e) {
  py::dict info;
  info["end"] = env::toString(s.r.end);
  info["sim_seconds"] = s.r.sim_seconds;
  info["substeps"] = s.r.substeps;
  info["sim_time"] = s.sim_time;
  info["clipped"] = s.clipped;
  if (s.r.end == env::StepEnd::Fault) info["fault"] = e.lastFault();
  return info;
}

std::unique_ptr<env::CrawlerEnv> makeCrawlerEnv(std::shared_ptr<const robot::RobotModel> model,
                                                const env::CrawlerEnvConfig& config) {
  try {
    return std::make_unique<env::CrawlerEnv>(std::move(model), config);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

// Every call holds the env's mutex (Serial): rollout() runs without the GIL.
class PyEnv {
 public:
  PyEnv(const std::string& urdf, const py::dict& config, const py::dict& robot,
        const py::object& max_episode_steps, bool clip_actions, const py::object& frame_fps)
      : urdf_(urdf),
        rules_{episodeLimit("CrawlerEnv", max_episode_steps), clip_actions},
        model_(loadModel(urdf, robotSpec(robot))) {
    episode_.env = makeCrawlerEnv(model_, envConfig(config));
    if (!frame_fps.is_none()) {
      try {
        episode_.captureFrames(core::realNumber("render_fps", sourceNumber("render_fps", frame_fps),
                                                1e-3, 1000.0));
      } catch (const std::invalid_argument& e) {
        throw py::value_error(std::string("CrawlerEnv: ") + e.what());
      }
    }
  }

  // seed None is 0: the env is deterministic, the seed changes nothing (Gymnasium's reset(seed=)).
  py::array_t<double> reset(const py::object& seed_arg) {
    const std::uint64_t seed = seed_arg.is_none() ? 0 : seedArg("CrawlerEnv.reset", seed_arg);
    Serial serial(mutex_);
    return toArray(episode_.reset(seed));
  }

  py::tuple step(const py::handle& action) {
    Serial serial(mutex_);
    if (!episode_.can_step)
      throw py::value_error(episode_.was_reset
                                ? "CrawlerEnv.step: the episode terminated (a physics fault or "
                                  "a fall): call reset()"
                                : "CrawlerEnv.step: call reset() first");
    const Eigen::VectorXd a = toVector(action, "CrawlerEnv.step: action");
    const bool clipped = checkAction(a, episode_.env->spaces().action, rules_, "CrawlerEnv.step");
    const Episode::Step s = episode_.step(a, clipped, rules_);
    return py::make_tuple(toArray(s.r.observation), s.r.reward, s.terminated, s.truncated,
                          stepInfo(s, *episode_.env));
  }

  // The same steps as one episode of the project's episode loop (env::runEpisode with the
  // actions as a SequenceController): its rewards, n of them, or fewer when the physics faults
  // or the robot falls (the episode ends at that step and, as every faulted or fallen episode,
  // is worth 0: its rewards are 0). For the benchmark against Python's loop. No truncation: the
  // actions say how long the episode is. Afterwards the env is where the episode left it
  // (step() goes on from there, unless it faulted or fell).
  py::array_t<double> rollout(const py::array_t<double, py::array::c_style | py::array::forcecast>& actions,
                              const py::object& seed_arg) {
    const std::uint64_t seed = seedArg("CrawlerEnv.rollout", seed_arg);
    const int J = model_->actionSize();
    if (actions.ndim() != 2 || actions.shape(1) != J)
      throw py::value_error("CrawlerEnv.rollout: actions must be (n, " + std::to_string(J) + ")");
    const auto n = actions.shape(0);
    Eigen::MatrixXd a(J, n);  // column t: decision t
    for (py::ssize_t i = 0; i < n; ++i)
      for (int j = 0; j < J; ++j) a(j, i) = actions.data()[i * J + j];
    Serial serial(mutex_);
    env::EpisodeRun run;
    {
      py::gil_scoped_release release;
      struct Bookkeeping final : env::EpisodeObserver {
        Episode* episode = nullptr;
        void started(const Eigen::VectorXd&) override { episode->afterReset(); }
        bool stepped(int, const Eigen::VectorXd&, const Eigen::VectorXd&,
                     const env::StepResult&) override {
          ++episode->steps;
          return true;
        }
      } book;
      book.episode = &episode_;
      if (n == 0) {
        episode_.reset(seed);
      } else {
        env::SequenceController replay(std::move(a));
        run = env::runEpisode(*episode_.env, replay, static_cast<int>(n), seed, &book);
        if (run.episode.faulted || run.episode.fell) episode_.can_step = false;
      }
    }
    py::array_t<double> rewards(run.episode.length());
    std::copy(run.episode.rewards.data(), run.episode.rewards.data() + run.episode.length(),
              rewards.mutable_data());
    return rewards;
  }

  // The poses captured since the reset or the last call (rgb_array_list), taken.
  std::vector<render::LinkPoses> takeFrames() {
    Serial serial(mutex_);
    return std::exchange(episode_.frames, {});
  }

  // f(env) with the env's mutex held: the read-only properties (state another thread's
  // rollout() may be changing).
  template <class F>
  auto read(F f) {
    Serial serial(mutex_);
    return f(static_cast<const env::CrawlerEnv&>(*episode_.env));
  }
  const robot::RobotModel& model() const { return *model_; }
  const std::string& urdf() const { return urdf_; }
  std::optional<int> maxEpisodeSteps() const { return rules_.max_steps; }
  int elapsedSteps() {
    Serial serial(mutex_);
    return episode_.steps;
  }

 private:
  std::string urdf_;
  EpisodeRules rules_;
  std::shared_ptr<const robot::RobotModel> model_;
  Episode episode_;
  std::mutex mutex_;
};

// A property of the env, read with its mutex held.
template <class F>
auto envRead(F f) {
  return [f](PyEnv& e) { return e.read(f); };
}

// ---- vector env --------------------------------------------------------------------------

// n CrawlerEnvs of one robot (the model shared, read-only), stepped at once on a TBB arena of
// `threads` with the GIL released. Every env is an Episode with the rules of CrawlerEnv, so env
// i gives what a CrawlerEnv reset with the same seed and given the same actions gives, bit for
// bit, whatever the threads (one env is only ever touched by one thread at a time, and nothing
// is shared but the model). Autoreset as Gymnasium documents it:
//  - next_step (Gymnasium 1.x's default): an env whose episode ended (terminated or truncated)
//    is reset by the next step() instead of stepped: that call returns its reset observation,
//    reward 0, terminated = truncated = False, and no step info; its action is ignored;
//  - same_step (Gymnasium 0.29's SyncVectorEnv): the env is reset in the step that ended the
//    episode; the returned observation is the reset one, the last one is in
//    infos["final_observation"] and that step's info in infos["final_info"].
// Two ways to step (not mixed: each refuses while the other has steps outstanding):
//  - step(actions): every env at once, in lockstep (Gymnasium's vector API): a call lasts as
//    long as its slowest env's step;
//  - asyncReset / send(actions, env_ids) / recv() (EnvPool's asynchronous API, Weng et al.
//    2022): send queues steps of some envs and returns at once; `threads` worker threads take
//    them in order, one env's step at a time per thread; recv returns the first `batch_size`
//    steps to finish, whichever envs they are, with their env ids. With
//    batch_size < num_envs no thread waits for a slower env, so the steps per second do not
//    stop at the lockstep bound. Each env still gives what a CrawlerEnv given the same actions
//    gives, bit for bit; only the order in which envs come back depends on the timing.
class PyVectorEnv {
 public:
  PyVectorEnv(const std::string& urdf, const py::dict& config, const py::dict& robot,
              const py::object& max_episode_steps, bool clip_actions, const py::object& num_envs,
              const py::object& threads, const std::string& autoreset_mode,
              const py::object& batch_size)
      : rules_{episodeLimit("VectorEnv", max_episode_steps), clip_actions} {
    const auto n = static_cast<std::size_t>(wholeArg("VectorEnv", "num_envs", num_envs, 1, 4096));
    batch_size_ = batch_size.is_none()
                      ? n
                      : static_cast<std::size_t>(wholeArg("VectorEnv", "batch_size", batch_size, 1,
                                                          static_cast<std::int64_t>(n)));
    if (autoreset_mode != "next_step" && autoreset_mode != "same_step")
      throw py::value_error("VectorEnv: autoreset_mode must be 'next_step' or 'same_step', not '" +
                            autoreset_mode + "'");
    same_step_ = autoreset_mode == "same_step";
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads_ = threads.is_none() ? std::min(static_cast<int>(n), cores)
                                 : static_cast<int>(wholeArg("VectorEnv", "threads", threads, 1, 1024));
    const env::CrawlerEnvConfig c = envConfig(config);
    model_ = loadModel(urdf, robotSpec(robot));
    episodes_.resize(n);
    for (Episode& e : episodes_) e.env = makeCrawlerEnv(model_, c);
    autoreset_.assign(n, 0);
    outstanding_.assign(n, 0);
    last_obs_.resize(n);
    if (threads_ > 1) arena_ = std::make_unique<tbb::task_arena>(threads_);
  }
  PyVectorEnv(const PyVectorEnv&) = delete;
  PyVectorEnv& operator=(const PyVectorEnv&) = delete;
  ~PyVectorEnv() {  // the workers finish the step they are in; queued steps are dropped
    {
      std::lock_guard<std::mutex> lock(async_mutex_);
      stopping_ = true;
    }
    work_cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  std::size_t size() const { return episodes_.size(); }
  int threads() const { return threads_; }
  const env::Spaces& spaces() const { return episodes_.front().env->spaces(); }
  std::optional<int> maxEpisodeSteps() const { return rules_.max_steps; }
  bool sameStep() const { return same_step_; }
  std::size_t batchSize() const { return batch_size_; }

  // seed: None (every env 0, as CrawlerEnv.reset), an int s (env i: s + i, Gymnasium's
  // SyncVectorEnv) or a list of one seed (or None) per env; each by the number rule.
  py::array_t<double> reset(const py::object& seed) {
    refuseDuringCollect("VectorEnv.reset");
    const std::size_t n = size();
    std::vector<std::uint64_t> seeds(n, 0);
    if (py::isinstance<py::list>(seed) || py::isinstance<py::tuple>(seed)) {
      const auto list = py::reinterpret_borrow<py::sequence>(seed);
      if (list.size() != n)
        throw py::value_error("VectorEnv.reset: " + std::to_string(list.size()) +
                              " seeds for " + std::to_string(n) + " envs");
      for (std::size_t i = 0; i < n; ++i) {
        const py::object s = list[i];
        seeds[i] = s.is_none() ? 0 : seedArg("VectorEnv.reset", s);
      }
    } else if (!seed.is_none()) {
      const std::uint64_t s = seedArg("VectorEnv.reset", seed);
      if (s > std::numeric_limits<std::uint64_t>::max() - (n - 1))
        throw py::value_error("VectorEnv.reset: seed + num_envs - 1 must fit in 64 bits, not " +
                              std::to_string(s) + " + " + std::to_string(n - 1));
      for (std::size_t i = 0; i < n; ++i) seeds[i] = s + i;
    }
    const int S = spaces().observation.size();
    py::array_t<double> obs({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(S)});
    double* o = obs.mutable_data();
    Serial serial(mutex_);
    refuseOutstanding("VectorEnv.reset");
    {
      py::gil_scoped_release release;
      forEach([&](std::size_t i) {
        const Eigen::VectorXd x = episodes_[i].reset(seeds[i]);
        std::copy(x.data(), x.data() + S, o + i * S);
        last_obs_[i] = x;
      });
    }
    autoreset_.assign(n, 0);
    return obs;
  }

  // (obs, rewards, terminated, truncated, columns): columns holds the per-env info as arrays
  // (__init__.py makes Gymnasium's infos of them).
  py::tuple step(const py::handle& actions_arg) {
    refuseDuringCollect("VectorEnv.step");
    Serial serial(mutex_);
    refuseOutstanding("VectorEnv.step");
    const std::size_t n = size();
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    std::vector<Job> jobs = checkedJobs("VectorEnv.step", actions_arg, all);
    std::vector<Row> rows(n);
    {
      py::gil_scoped_release release;
      forEach([&](std::size_t i) { rows[i] = stepEnv(jobs[i]); });
    }
    return toPython(rows, false);
  }

  // collect(policy, steps): `steps` calls of every env, as `steps` step() calls would make,
  // each env's action from policy(obs, env_id) (obs: the observation the env's last call
  // returned, a fresh (S,) array; the action (J,), checked as step() checks it). Env i runs on
  // worker i % threads from start to end, asking the policy and stepping in turn: the policy
  // is called on that worker with the GIL held, the step runs with it released, so no env
  // waits for another and no result is handed between threads. Each env gives, bit for bit,
  // what step() gives it for the same actions; the order of the policy's calls across envs
  // depends on the timing. Returns (obs (steps + 1, n, S): obs[0] the observations at the
  // start; actions (steps, n, J) as the policy gave them; rewards, terminated, truncated
  // (steps, n); columns: step()'s per-env info columns, each with a leading steps axis).
  // An exception in the policy or a refused action stops every worker after its current call
  // and is raised; so is Ctrl-C (KeyboardInterrupt, checked every 0.1 s). Either way the envs
  // keep the steps they made.
  py::tuple collect(const py::object& policy, const py::handle& steps_arg) {
    const std::string where = "VectorEnv.collect";
    refuseDuringCollect(where);
    const auto steps =
        static_cast<std::size_t>(wholeArg(where, "steps", steps_arg, 1, 1000000000));
    if (!PyCallable_Check(policy.ptr()))
      throw py::type_error(where + ": policy must be callable as policy(obs, env_id) -> action");
    Serial serial(mutex_);
    refuseOutstanding(where);
    const std::size_t n = size();
    for (std::size_t i = 0; i < n; ++i)
      if (!episodes_[i].was_reset) throw py::value_error(where + ": call reset() first");
    const int S = spaces().observation.size(), J = spaces().action.size();
    const auto N = static_cast<py::ssize_t>(n), T = static_cast<py::ssize_t>(steps);
    struct Collecting {  // set while the workers run, whatever ends the collection
      std::atomic<bool>& flag;
      explicit Collecting(std::atomic<bool>& f) : flag(f) { flag = true; }
      ~Collecting() { flag = false; }
    } collecting(collecting_);
    py::array_t<double> obs({T + 1, N, static_cast<py::ssize_t>(S)});
    py::array_t<double> actions({T, N, static_cast<py::ssize_t>(J)});
    double* o = obs.mutable_data();
    double* a = actions.mutable_data();
    for (std::size_t i = 0; i < n; ++i)
      std::copy(last_obs_[i].data(), last_obs_[i].data() + S, o + i * std::size_t(S));
    std::vector<Row> rows(steps * n);
    std::atomic<bool> stop{false};
    std::mutex error_mutex;
    std::exception_ptr error;
    const std::size_t workers = std::min<std::size_t>(std::size_t(threads_), n);
    auto work = [&](std::size_t w) {
      py::gil_scoped_acquire gil;
      try {
        for (std::size_t t = 0; t < steps && !stop; ++t) {
          for (std::size_t i = w; i < n && !stop; i += workers) {
            const std::string at = where + ": env " + std::to_string(i) + ", step " +
                                   std::to_string(t);
            py::array_t<double> x(S);
            std::copy(last_obs_[i].data(), last_obs_[i].data() + S, x.mutable_data());
            const py::object result = policy(x, i);
            const Array act =
                numberArray(result, at + ": the policy's action is not an array of numbers");
            if (act.ndim() != 1 || act.shape(0) != J)
              throw py::value_error(at + ": the policy's action must have shape (" +
                                    std::to_string(J) + ",)");
            Job job;
            job.env = i;
            job.action = Eigen::Map<const Eigen::VectorXd>(act.data(), J);
            if (!autoreset_[i]) job.clipped = checkAction(job.action, spaces().action, rules_, at);
            std::copy(act.data(), act.data() + J, a + (t * n + i) * std::size_t(J));
            py::gil_scoped_release release;
            rows[t * n + i] = stepEnv(job);
          }
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    };
    if (workers == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      std::mutex done_mutex;
      std::condition_variable done_cv;
      std::size_t done = 0;
      auto finish = [&] {
        py::gil_scoped_release release;
        for (std::thread& t : pool) t.join();
      };
      {
        py::gil_scoped_release release;
        try {
          for (std::size_t w = 0; w < workers; ++w)
            pool.emplace_back([&, w] {
              work(w);
              std::lock_guard<std::mutex> lock(done_mutex);
              ++done;
              done_cv.notify_all();
            });
        } catch (...) {  // no thread: the ones started stop after their current call
          stop = true;
          for (std::thread& t : pool) t.join();
          throw;
        }
      }
      for (;;) {
        bool all_done;
        {
          py::gil_scoped_release release;
          std::unique_lock<std::mutex> lock(done_mutex);
          all_done = done_cv.wait_for(lock, std::chrono::milliseconds(100),
                                      [&] { return done == workers; });
        }
        if (all_done) break;
        if (PyErr_CheckSignals() != 0) {  // Ctrl-C: the workers stop after their current call
          stop = true;
          py::error_already_set interrupted;
          finish();
          throw interrupted;
        }
      }
      finish();
    }
    if (error) std::rethrow_exception(error);
    py::dict c = rowColumns(rows, {T, N}, false);
    const Array stepped_obs = c.attr("pop")("observations");  // obs[1:], after the start's row
    std::copy(stepped_obs.data(), stepped_obs.data() + stepped_obs.size(), o + n * std::size_t(S));
    return py::make_tuple(obs, actions, c);
  }

  // Resets every env as reset(seed) does and makes their reset observations the first results
  // recv() returns (in env order; stepped = False, reward 0).
  py::array_t<double> asyncReset(const py::object& seed) {
    refuseDuringCollect("VectorEnv.async_reset");
    py::array_t<double> obs = reset(seed);  // refuses while steps are outstanding
    Serial serial(mutex_);
    startWorkers();  // under mutex_: the workers start only here, before any send
    std::lock_guard<std::mutex> lock(async_mutex_);
    const int S = spaces().observation.size();
    for (std::size_t i = 0; i < size(); ++i) {
      Row r;
      r.env = i;
      r.obs = Eigen::Map<const Eigen::VectorXd>(obs.data() + i * S, S);
      ready_.push_back(std::move(r));
      outstanding_[i] = 1;
    }
    return obs;
  }

  // Queues a step of each env in env_ids (distinct, none outstanding: every env sent or reset
  // since its last result must be received first) with its row of actions (len(env_ids), J);
  // returns at once. Actions are checked before any is queued, as by step().
  void send(const py::handle& actions_arg, const py::handle& ids_arg) {
    refuseDuringCollect("VectorEnv.send");
    Serial serial(mutex_);
    if (!async_started_) throw py::value_error("VectorEnv.send: call async_reset() first");
    std::vector<std::size_t> ids;
    const std::size_t n = size();
    for (const py::handle& h : py::reinterpret_borrow<py::iterable>(ids_arg)) {
      const auto i = static_cast<std::size_t>(
          wholeArg("VectorEnv.send", "env_id", py::reinterpret_borrow<py::object>(h), 0,
                   static_cast<std::int64_t>(n - 1)));
      if (std::find(ids.begin(), ids.end(), i) != ids.end())
        throw py::value_error("VectorEnv.send: env " + std::to_string(i) + " twice in env_ids");
      ids.push_back(i);
    }
    {
      std::lock_guard<std::mutex> lock(async_mutex_);
      for (std::size_t i : ids)
        if (outstanding_[i])
          throw py::value_error("VectorEnv.send: env " + std::to_string(i) +
                                " has a result not yet received (recv() it first)");
    }
    std::vector<Job> jobs = checkedJobs("VectorEnv.send", actions_arg, ids);
    {
      std::lock_guard<std::mutex> lock(async_mutex_);
      for (Job& j : jobs) {
        outstanding_[j.env] = 1;
        queue_.push_back(std::move(j));
      }
    }
    work_cv_.notify_all();
  }

  // The first batch_size results to come in (steps sent, or async_reset's observations), in
  // the order they finished: step()'s tuple for those envs, columns["env_id"] naming them.
  // Only the queues are touched, under async_mutex_ and never with the GIL held (a thread
  // sending meanwhile holds the GIL while it takes async_mutex_).
  py::tuple recv() {
    if (!async_started_) throw py::value_error("VectorEnv.recv: call async_reset() first");
    std::vector<Row> rows;
    std::size_t waiting = 0;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(async_mutex_);
      waiting = static_cast<std::size_t>(
          std::count(outstanding_.begin(), outstanding_.end(), char(1)));
      if (waiting >= batch_size_) {
        ready_cv_.wait(lock, [&] { return ready_.size() >= batch_size_; });
        for (std::size_t k = 0; k < batch_size_; ++k) {
          rows.push_back(std::move(ready_.front()));
          ready_.pop_front();
          outstanding_[rows.back().env] = 0;
        }
      }
    }
    if (rows.empty())
      throw py::value_error("VectorEnv.recv: " + std::to_string(waiting) +
                            " results outstanding, fewer than batch_size = " +
                            std::to_string(batch_size_) + " (send() more steps first)");
    for (const Row& r : rows)
      if (r.error) std::rethrow_exception(r.error);
    return toPython(rows, true);
  }

 private:
  // One env's step to run: its action (checked) and whether it lies outside the box.
  struct Job {
    std::size_t env = 0;
    Eigen::VectorXd action;
    bool clipped = false;
  };
  // What one env's step (or next-step autoreset) gives: a row of step()'s columns.
  struct Row {
    std::size_t env = 0;
    Eigen::VectorXd obs, final_obs;
    double reward = 0.0, sim_seconds = 0.0, sim_time = 0.0;
    bool terminated = false, truncated = false, stepped = false, clipped = false, ended = false;
    std::int64_t substeps = 0;
    std::int8_t end = -1;  // env::StepEnd, -1: no step (a reset)
    std::string fault;
    std::exception_ptr error;  // the step threw (recv rethrows it)
  };

  // While collect() runs, the env's other calls would wait for it, and from inside its policy
  // forever: they are refused instead.
  void refuseDuringCollect(const std::string& where) const {
    if (collecting_)
      throw py::value_error(where + ": collect() is running (its policy must not call the env)");
  }

  void refuseOutstanding(const std::string& where) {
    std::lock_guard<std::mutex> lock(async_mutex_);
    const auto waiting = std::count(outstanding_.begin(), outstanding_.end(), char(1));
    if (waiting > 0)
      throw py::value_error(where + ": " + std::to_string(waiting) +
                            " sent steps or async_reset results not yet received (recv() them "
                            "first: step/reset and send/recv do not mix)");
  }

  // The rows of `actions` (len(ids), J) as jobs for the envs `ids`: every env reset, every action
  // checked (not those of envs a next-step autoreset ignores), before any env moves.
  std::vector<Job> checkedJobs(const std::string& where, const py::handle& actions_arg,
                               const std::vector<std::size_t>& ids) {
    const int J = spaces().action.size();
    for (std::size_t i : ids)
      if (!episodes_[i].was_reset) throw py::value_error(where + ": call reset() first");
    const Array actions = numberArray(actions_arg, where + ": actions: not an array of numbers");
    const auto k = static_cast<py::ssize_t>(ids.size());
    if (actions.ndim() != 2 || actions.shape(0) != k || actions.shape(1) != J) {
      std::string shape;
      for (py::ssize_t d = 0; d < actions.ndim(); ++d)
        shape += (d ? ", " : "") + std::to_string(actions.shape(d));
      throw py::value_error(where + ": actions must be (" +
                            std::string(ids.size() == size() ? "num_envs" : "len(env_ids)") +
                            ", J) = (" + std::to_string(ids.size()) + ", " + std::to_string(J) +
                            "), not (" + shape + (actions.ndim() == 1 ? ",)" : ")"));
    }
    std::vector<Job> jobs(ids.size());
    for (std::size_t r = 0; r < ids.size(); ++r) {
      Job& j = jobs[r];
      j.env = ids[r];
      j.action = Eigen::Map<const Eigen::VectorXd>(actions.data() + r * static_cast<std::size_t>(J), J);
      if (!autoreset_[j.env])
        j.clipped = checkAction(j.action, spaces().action, rules_,
                                where + ": env " + std::to_string(j.env));
    }
    return jobs;
  }

  // Env j.env's step, or its reset when a next-step autoreset is due. Touches that env only, so
  // the envs of one call run on any threads at once.
  Row stepEnv(const Job& j) {
    Episode& e = episodes_[j.env];
    Row row;
    row.env = j.env;
    if (autoreset_[j.env]) {  // next_step: this call resets the env
      row.obs = e.reset(0);
      autoreset_[j.env] = 0;
      last_obs_[j.env] = row.obs;
      return row;
    }
    const Episode::Step s = e.step(j.action, j.clipped, rules_);
    row.reward = s.r.reward;
    row.terminated = s.terminated;
    row.truncated = s.truncated;
    row.stepped = true;
    row.clipped = s.clipped;
    row.sim_seconds = s.r.sim_seconds;
    row.sim_time = s.sim_time;
    row.substeps = s.r.substeps;
    row.end = static_cast<std::int8_t>(s.r.end);
    if (s.r.end == env::StepEnd::Fault) row.fault = e.env->lastFault();
    row.ended = s.terminated || s.truncated;
    if (row.ended && same_step_) {
      row.final_obs = s.r.observation;
      row.obs = e.reset(0);
    } else {
      row.obs = s.r.observation;
    }
    autoreset_[j.env] = !same_step_ && row.ended;
    last_obs_[j.env] = row.obs;
    return row;
  }

  // The rows' columns as arrays of shape `lead` ({N}: step() and recv(), rows in their order;
  // {T, N}: collect(), row t * N + i): observations and final_observation (lead x S), rewards,
  // terminated, truncated, the info columns, fault (text, in nested lists of the same shape) and,
  // with env_ids, env_id.
  py::dict rowColumns(const std::vector<Row>& rows, const std::vector<py::ssize_t>& lead,
                      bool env_ids) const {
    const int S = spaces().observation.size();
    std::vector<py::ssize_t> with_s = lead;
    with_s.push_back(S);
    py::array_t<double> obs(with_s), final_obs(with_s), rewards(lead), sim_seconds(lead),
        sim_time(lead);
    py::array_t<bool> terminated(lead), truncated(lead), stepped(lead), clip(lead), ended(lead);
    py::array_t<std::int64_t> substeps(lead), ids(lead);
    py::array_t<std::int8_t> end(lead);
    double *o = obs.mutable_data(), *fo = final_obs.mutable_data();
    std::fill(fo, fo + rows.size() * std::size_t(S), 0.0);
    const std::size_t per_list = static_cast<std::size_t>(lead.back());
    py::list faults, row_faults;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const Row& w = rows[k];
      std::copy(w.obs.data(), w.obs.data() + S, o + k * std::size_t(S));
      if (w.final_obs.size() == S)
        std::copy(w.final_obs.data(), w.final_obs.data() + S, fo + k * std::size_t(S));
      rewards.mutable_data()[k] = w.reward;
      sim_seconds.mutable_data()[k] = w.sim_seconds;
      sim_time.mutable_data()[k] = w.sim_time;
      terminated.mutable_data()[k] = w.terminated;
      truncated.mutable_data()[k] = w.truncated;
      stepped.mutable_data()[k] = w.stepped;
      clip.mutable_data()[k] = w.clipped;
      ended.mutable_data()[k] = w.ended;
      substeps.mutable_data()[k] = w.substeps;
      ids.mutable_data()[k] = static_cast<std::int64_t>(w.env);
      end.mutable_data()[k] = w.end;
      (lead.size() == 1 ? faults : row_faults).append(w.fault);
      if (lead.size() > 1 && (k + 1) % per_list == 0) {
        faults.append(row_faults);
        row_faults = py::list();
      }
    }
    py::dict c;
    c["observations"] = obs;
    c["rewards"] = rewards;
    c["terminated"] = terminated;
    c["truncated"] = truncated;
    c["stepped"] = stepped;
    c["end"] = end;
    c["sim_seconds"] = sim_seconds;
    c["substeps"] = substeps;
    c["sim_time"] = sim_time;
    c["clipped"] = clip;
    c["fault"] = faults;
    c["ended"] = ended;
    c["final_observation"] = final_obs;
    if (env_ids) c["env_id"] = ids;
    return c;
  }

  // (obs, rewards, terminated, truncated, columns) of these rows, in their order; with env_ids,
  // columns["env_id"] says whose they are.
  py::tuple toPython(const std::vector<Row>& rows, bool env_ids) const {
    py::dict c = rowColumns(rows, {static_cast<py::ssize_t>(rows.size())}, env_ids);
    const py::object pop = c.attr("pop");
    const py::object obs = pop("observations"), rewards = pop("rewards"),
                     terminated = pop("terminated"), truncated = pop("truncated");
    return py::make_tuple(obs, rewards, terminated, truncated, c);
  }

  // A queued step, run on any thread without a lock: its row, or the error it threw.
  Row runJob(const Job& job) {
    try {
      return stepEnv(job);
    } catch (...) {
      Row row;
      row.env = job.env;
      row.error = std::current_exception();
      return row;
    }
  }

  // The asynchronous API's `threads` workers (started by the first asyncReset): each takes the
  // oldest queued step, runs it without the lock and posts its row.
  void startWorkers() {
    if (async_started_) return;
    async_started_ = true;
    for (int t = 0; t < threads_; ++t)
      workers_.emplace_back([this] {
        std::unique_lock<std::mutex> lock(async_mutex_);
        for (;;) {
          work_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
          if (stopping_) return;
          Job job = std::move(queue_.front());
          queue_.pop_front();
          lock.unlock();
          Row row = runJob(job);
          lock.lock();
          ready_.push_back(std::move(row));
          ready_cv_.notify_all();
        }
      });
  }

  // f(i) for every env, on the arena's threads (one env per task) or in order.
  template <class F>
  void forEach(F f) {
    const std::size_t n = size();
    if (!arena_) {
      for (std::size_t i = 0; i < n; ++i) f(i);
      return;
    }
    std::vector<std::exception_ptr> errors(n);
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                            try {
                              f(i);
                            } catch (...) {
                              errors[i] = std::current_exception();
                            }
                          }
                        },
                        tbb::simple_partitioner());
    });
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  EpisodeRules rules_;
  bool same_step_ = false;
  int threads_ = 1;
  std::shared_ptr<const robot::RobotModel> model_;
  std::vector<Episode> episodes_;
  std::vector<char> autoreset_;  // per env: a next-step autoreset is due (char: envs on threads)
  std::vector<Eigen::VectorXd> last_obs_;  // per env: the observation its last call returned
  std::atomic<bool> collecting_{false};     // collect() is running
  std::unique_ptr<tbb::task_arena> arena_;
  std::mutex mutex_;  // one Python call at a time
  // the asynchronous API: steps queued, rows finished, per env "sent or reset, not received"
  std::size_t batch_size_ = 1;
  std::mutex async_mutex_;
  std::condition_variable work_cv_, ready_cv_;
  std::deque<Job> queue_;
  std::deque<Row> ready_;
  std::vector<char> outstanding_;
  std::vector<std::thread> workers_;
  bool async_started_ = false, stopping_ = false;
};

// ---- policies ----------------------------------------------------------------------------

struct PyPolicy {
  std::shared_ptr<const policy::Policy> policy;  // of any class of the registry
  std::string urdf;  // the robot it was trained on, as recorded ("" when unknown)
  // sample() without a seed draws from this generator: seed 0 at construction (every seed of
  // the program defaults to 0), seed() reseeds it; copies and pickles carry its state.
  core::Rng rng{0};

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
  } catch (const core::OutputFileError& e) {
    throwOSError(e.what());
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
  // the method's diagnostic columns (learn/method.hpp), the shared ones between best_value and
  // episodes and its own after eval_fell, as in curve.csv
  const std::vector<learn::DiagnosticColumn> diagnostics = learn::diagnosticColumns(l.method());
  auto diagnostic = [&](std::size_t k) {
    return column([k](const learn::Record& r) {
      return k < r.diagnostics.size() ? r.diagnostics[k] : std::nan("");
    });
  };
  for (std::size_t k = 0; k < learn::kSharedDiagnostics; ++k)
    d[diagnostics[k].name.c_str()] = diagnostic(k);
  d["episodes"] = column([](const learn::Record& r) { return static_cast<double>(r.episodes); });
  d["faulted_episodes"] =
      column([](const learn::Record& r) { return static_cast<double>(r.faulted_episodes); });
  d["eval_faulted"] =
      column([](const learn::Record& r) { return static_cast<double>(r.eval_faulted); });
  d["fell_episodes"] =
      column([](const learn::Record& r) { return static_cast<double>(r.fell_episodes); });
  d["eval_fell"] = column([](const learn::Record& r) { return static_cast<double>(r.eval_fell); });
  for (std::size_t k = learn::kSharedDiagnostics; k < diagnostics.size(); ++k)
    d[diagnostics[k].name.c_str()] = diagnostic(k);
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
    subject.setEnv(ec);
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
            d["ess_mean"] = r.diagnostics[learn::kEssMean];
            d["faulted_episodes"] = r.faulted_episodes;
            d["fell_episodes"] = r.fell_episodes;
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
  // The frames of the poses the env captured at fixed simulated time since its reset or the
  // last call (rgb_array_list), oldest first.
  py::list renderFrames(PyEnv& env) {
    if (&env.model() != &model_)
      throw py::value_error("Renderer.render: env is not the one this renderer was made for");
    Serial serial(mutex_);
    const std::vector<render::LinkPoses> frames = env.takeFrames();
    py::list out;
    if (frames.empty()) return out;
    if (!camera_) {
      render::Camera base;
      if (!follow_) base.mode = render::Camera::Mode::Fixed;
      camera_ = render::frameRobot(model_, frames.front(), base, follow_ ? 0.9 : 1.5);
    }
    std::vector<render::Image> imgs(frames.size());
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < frames.size(); ++i) imgs[i] = renderer_->render(frames[i], *camera_);
    }
    for (render::Image& img : imgs) out.append(frameArray(std::move(img)));
    return out;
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

  m.attr("_version") = CRAWLER_PYTHON_VERSION;
  // where the installed module finds the installed data (PREFIX/share/crawler), relative to its
  // own folder; else the source tree it was built from (as the program's app/data_dir.cpp)
  m.attr("_data_from_module") = CRAWLER_DATA_FROM_MODULE;
  m.attr("_source_data_dir") = CRAWLER_SOURCE_DATA_DIR;
  {
    py::list ends;  // VectorEnv's info "end" codes: env::StepEnd in order
    for (env::StepEnd e : {env::StepEnd::Reached, env::StepEnd::TouchChanged, env::StepEnd::Timeout,
                           env::StepEnd::Fault, env::StepEnd::Fell})
      ends.append(env::toString(e));
    m.attr("_step_ends") = ends;
  }

  py::class_<PyEnv>(m, "_CrawlerEnv")
      .def(py::init<const std::string&, const py::dict&, const py::dict&, const py::object&, bool,
                    const py::object&>(),
           py::arg("urdf"), py::arg("config"), py::arg("robot") = py::dict(),
           py::arg("max_episode_steps") = py::none(), py::arg("clip_actions") = true,
           py::arg("frame_fps") = py::none())
      .def("reset", &PyEnv::reset, py::arg("seed"))
      .def("step", &PyEnv::step, py::arg("action"))
      .def_property_readonly("elapsed_steps", &PyEnv::elapsedSteps)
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

  py::class_<PyVectorEnv>(m, "_VectorEnv")
      .def(py::init<const std::string&, const py::dict&, const py::dict&, const py::object&, bool,
                    const py::object&, const py::object&, const std::string&, const py::object&>(),
           py::arg("urdf"), py::arg("config"), py::arg("robot"), py::arg("max_episode_steps"),
           py::arg("clip_actions"), py::arg("num_envs"), py::arg("threads"),
           py::arg("autoreset_mode"), py::arg("batch_size"))
      .def("reset", &PyVectorEnv::reset, py::arg("seeds"))
      .def("step", &PyVectorEnv::step, py::arg("actions"))
      .def("async_reset", &PyVectorEnv::asyncReset, py::arg("seeds"))
      .def("send", &PyVectorEnv::send, py::arg("actions"), py::arg("env_ids"))
      .def("recv", &PyVectorEnv::recv)
      .def("collect", &PyVectorEnv::collect, py::arg("policy"), py::arg("steps"))
      .def_property_readonly("batch_size", &PyVectorEnv::batchSize)
      .def_property_readonly("num_envs", &PyVectorEnv::size)
      .def_property_readonly("threads", &PyVectorEnv::threads)
      .def_property_readonly("max_episode_steps", &PyVectorEnv::maxEpisodeSteps)
      .def_property_readonly("observation_low", [](const PyVectorEnv& v) { return toArray(v.spaces().observation.low); })
      .def_property_readonly("observation_high", [](const PyVectorEnv& v) { return toArray(v.spaces().observation.high); })
      .def_property_readonly("action_low", [](const PyVectorEnv& v) { return toArray(v.spaces().action.low); })
      .def_property_readonly("action_high", [](const PyVectorEnv& v) { return toArray(v.spaces().action.high); });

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
      .def("sample", [](PyPolicy& p, const py::handle& x, const py::object& seed,
                        const py::object& t) {
             const Eigen::VectorXd v = toVector(x, "Policy.sample: observation");
             if (v.size() != p.policy->shape().observation_size)
               throw py::value_error("Policy.sample: observation size " + std::to_string(v.size()) +
                                     " != " + std::to_string(p.policy->shape().observation_size));
             const int step = stepArg("Policy.sample", t);
             if (seed.is_none()) return toArray(p.policy->sampleAt(v, step, p.rng));
             core::Rng rng(seedArg("Policy.sample", seed));  // a generator of its own
             return toArray(p.policy->sampleAt(v, step, rng));
           }, py::arg("observation"), py::arg("seed") = py::none(), py::arg("t") = 0,
           "An action drawn from the policy at `observation` (decision t): from the policy's own "
           "generator (seed()), or, given a seed, from a new generator of that seed")
      .def("seed", [](PyPolicy& p, const py::object& seed) {
             p.rng.seed(seedArg("Policy.seed", seed));
           }, py::arg("seed"), "Reseeds the generator that sample() without a seed draws from")
      .def(py::pickle(
          [](const PyPolicy& p) {  // its class, sizes, parameters (exact), robot and generator
            std::ostringstream rng;
            rng << p.rng;
            return py::make_tuple(std::string(p.policy->shape().policy_class->name()),
                                  p.policy->shape().observation_size,
                                  p.policy->shape().action_size, toArray(p.policy->parameters()),
                                  p.urdf, rng.str());
          },
          [](const py::tuple& t) {
            if (t.size() != 6) throw py::value_error("Policy: not a pickled Policy");
            const policy::PolicyShape shape{t[1].cast<int>(), t[2].cast<int>(),
                                            &PyPolicy::classNamed(t[0].cast<std::string>())};
            PyPolicy p = PyPolicy::of(shape, toVector(t[3], "Policy: parameters"),
                                      t[4].cast<std::string>());
            std::istringstream rng(t[5].cast<std::string>());
            rng >> p.rng;
            if (!rng) throw py::value_error("Policy: not a pickled Policy (generator state)");
            return p;
          }))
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
             learn::writeCurveCsv(s, r.learner->records(), r.learner->method());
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
      .def("render_frames", &PyRenderer::renderFrames, py::arg("env"))
      .def("reset_camera", &PyRenderer::resetCamera);
  m.def("write_png", [](const std::string& path, const py::handle& frame) {
          const render::Image img = imageOf(frame);
          try {
            render::writePng(path, img);
          } catch (const core::OutputFileError& e) {
            throwOSError(e.what());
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
