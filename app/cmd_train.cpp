// `crawler train`: learn a policy for a URDF robot (or the toy crawler) with any registered
// method (learn/method.hpp), writing DIR/curve.csv, DIR/policy.json and DIR/checkpoint.bin. A
// checkpoint is saved at every evaluation record, so `--resume` continues an interrupted run
// exactly. DIR/options.toml holds every option's effective value (crawler --options
// DIR/options.toml train repeats the run). On a terminal, a progress line updated in place sits
// below the record lines.
#include <sys/ioctl.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/toy_env.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/learn/curve.hpp"
#include "crawler/io/training_run.hpp"
#include "crawler/learn/learner.hpp"
#include "policy_file.hpp"

namespace crawler::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TrainOptions {
  std::string urdf;
  bool toy = false;
  std::string method = "ga-is";
  std::string policy_class = "sigmoid-gaussian";
  std::uint64_t steps = 0;
  std::uint64_t seed = 0;
  std::string out;
  bool resume = false;
  bool force = false;
  std::uint64_t eval_every = 1000;
  int eval_episodes = 10;
  int eval_steps = 20;
  int threads = 1;
  bool quiet = false;
  RobotFlags robot;
  EnvFlags env;
  // The methods' settings (learn/settings.hpp): one flag per setting name, the union over the
  // methods; the value as given (empty: the method's default).
  struct SettingFlag {
    std::string name;  // the setting's name (the flag is --name with '-' for '_')
    std::string value;
    CLI::Option* option = nullptr;
  };
  std::vector<SettingFlag> settings;
};

learn::LearnerConfig configFrom(const TrainOptions& o) {
  learn::LearnerConfig c(o.method);
  std::vector<std::string> own;
  for (const core::Field& s : core::listFields(c.settings())) own.push_back(s.spec.name);
  for (const TrainOptions::SettingFlag& f : o.settings) {
    if (f.option->count() == 0 && f.value.empty()) continue;
    if (std::find(own.begin(), own.end(), f.name) == own.end()) {
      std::string list;
      for (const std::string& n : own) list += (list.empty() ? "" : ", ") + flagOf(n);
      throw InputError(flagOf(f.name) + " is not a setting of --method " + o.method + " (its " +
                       "settings: " + list + ")");
    }
    try {
      core::assignFieldText(c.settings(), f.name, f.value);
    } catch (const std::invalid_argument& e) {
      throw InputError(flagOf(f.name) + ": " + e.what());
    }
  }
  c.eval.every = o.eval_every;
  c.eval.episodes = o.eval_episodes;
  c.eval.episode_steps = o.eval_steps;
  c.validate();
  return c;
}

// options.toml shows the effective value of every setting of the method (its default when not
// given); the other methods' settings stay "(not set)".
void showEffectiveSettings(const TrainOptions& o, const learn::LearnerConfig& c) {
  for (const core::Field& s : core::listFields(c.settings()))
    for (const TrainOptions::SettingFlag& f : o.settings)
      if (f.name == s.spec.name && f.option->count() == 0)
        f.option->default_str(core::fieldText(s.value));
}

std::string fmt(double v, const char* f = "%.4f") {
  if (std::isnan(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string clockTime(double seconds) {
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// The progress line on a terminal: env steps / budget, iteration, the learner's own best value,
// the last evaluation, elapsed time and ETA, rewritten in place with '\r'. Record lines are
// printed above it. Off the terminal (or with --quiet) it prints nothing.
class ProgressLine {
 public:
  ProgressLine(bool enabled, std::uint64_t budget, std::uint64_t start_steps, const char* unit)
      : enabled_(enabled), budget_(budget), start_steps_(start_steps), unit_(unit) {}

  // A record line (with its newline), above the progress line.
  void printAbove(const std::string& line) {
    std::fputs(enabled_ ? ("\r\033[K" + line).c_str() : line.c_str(), stdout);
    shown_ = false;
    std::fflush(stdout);
  }

  void update(const learn::Learner& l, bool force = false) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (!force && shown_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::uint64_t steps = l.envSteps();
    const double done = static_cast<double>(steps - std::min(steps, start_steps_));
    std::string eta = "-";
    if (steps >= budget_)
      eta = "0:00";
    else if (done > 0.0 && elapsed > 0.0)
      eta = clockTime(elapsed * static_cast<double>(budget_ - steps) / done);
    const double best = l.bestValue();
    const double last_eval = l.records().empty() ? std::nan("") : l.records().back().eval_mean;
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "steps %llu/%llu (%.0f%%)  %s %llu  best(own) %s  eval %s %s  %s elapsed  ETA %s",
        static_cast<unsigned long long>(steps), static_cast<unsigned long long>(budget_),
        std::min(100.0, 100.0 * static_cast<double>(steps) / static_cast<double>(budget_)),
        l.method().iteration == "generation" ? "gen" : l.method().iteration.c_str(),
        static_cast<unsigned long long>(l.iterations()),
        std::isfinite(best) ? fmt(best).c_str() : "-", fmt(last_eval).c_str(), unit_,
        clockTime(elapsed).c_str(), eta.c_str());
    std::string line = buf;
    winsize ws{};
    if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1 && line.size() >= ws.ws_col)
      line.resize(ws.ws_col - 1u);  // a wrapped line cannot be rewritten with '\r'
    std::fputs(("\r" + line + "\033[K").c_str(), stdout);
    std::fflush(stdout);
    shown_ = true;
  }

  // Clears the progress line before the closing lines.
  void finish() {
    if (enabled_ && shown_) std::fputs("\r\033[K", stdout);
    shown_ = false;
    std::fflush(stdout);
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  std::uint64_t budget_, start_steps_;
  const char* unit_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now(), last_{};
};

void runTrain(const TrainOptions& o, const CLI::App& cmd) {
  if (o.toy == !o.urdf.empty())
    throw InputError(o.toy ? "--toy and --urdf exclude each other" : "--urdf URDF is required");
  const learn::LearnerConfig config = configFrom(o);  // std::invalid_argument -> exit 2
  // The budget is a hard cap (learn::Learner::run): a fresh run is refused before any work when
  // it cannot hold the first iteration.
  if (!o.resume) io::TrainingRun::checkBudget(config, o.steps);

  // one env per worker thread, all of one kind (the model is shared, read-only)
  env::EnvFactory makeEnv = [] { return std::make_unique<env::ToyCrawlerEnv>(); };
  const env::CrawlerEnvConfig env_settings = envConfigFrom(o.env);
  io::RunSubject subject;
  subject.urdf = "(toy)";
  if (!o.toy) {
    auto model = loadRobot(o.urdf, robotSpec(o.robot));
    if (!o.quiet) warnAboutRobot(*model);
    makeEnv = [model, env_settings] { return std::make_unique<env::CrawlerEnv>(model, env_settings); };
    // policy.json names its robot by absolute path: eval and render find it from any folder
    subject.urdf = fs::absolute(o.urdf).lexically_normal().string();
    subject.robot = robotSpec(o.robot);
    subject.setEnv(env_settings);
  }
  const std::unique_ptr<env::Env> env = makeEnv();
  learn::EnvPool pool(*env, makeEnv, o.threads);
  const policy::PolicyShape shape{env->spaces().observation.size(), env->spaces().action.size(),
                                  &policyClassOf(o.policy_class)};
  subject.env_description = env->describe();

  const fs::path dir(o.out);
  std::optional<io::TrainingRun> run;
  if (o.resume) {
    prepareOutputFolder(o.out, "train", true, true, false, {});
    run.emplace(io::TrainingRun::resume(dir, config, shape, o.seed, o.steps, subject));
  } else {
    run.emplace(io::TrainingRun::start(dir, config, shape, o.seed, o.steps, subject));
    prepareOutputFolder(o.out, "train", true, false, o.force, commandInputs(cmd));
  }
  learn::Learner& learner = run->learner();
  showEffectiveSettings(o, config);
  writeOptionsFile(dir, cmd);

  if (!o.quiet)
    std::printf("train %s on %s, seed %llu, budget %llu env steps, %d thread%s -> %s\n",
                config.method().c_str(), env->describe().c_str(),
                static_cast<unsigned long long>(o.seed), static_cast<unsigned long long>(o.steps),
                o.threads, o.threads == 1 ? "" : "s", dir.string().c_str());
  const std::string unit = env->rewardUnit();
  ProgressLine progress(!o.quiet && ::isatty(STDOUT_FILENO) == 1, o.steps, learner.envSteps(),
                        unit.c_str());
  // with the fall rule on, each record line also says how many episodes fell
  const bool falls = !o.toy && env_settings.max_tilt < 180.0;
  const auto sink = [&](const learn::Record& r) {
    if (!o.quiet) {
      char fell[96] = "";
      if (falls)
        std::snprintf(fell, sizeof fell, "  fell %llu of %llu (eval %llu)",
                      static_cast<unsigned long long>(r.fell_episodes),
                      static_cast<unsigned long long>(r.episodes),
                      static_cast<unsigned long long>(r.eval_fell));
      char line[320];
      std::snprintf(line, sizeof line,
                    "steps %8llu  eval %s +- %s  best(own) %s  ess %s (min %s)%s\n",
                    static_cast<unsigned long long>(r.env_steps), fmt(r.eval_mean).c_str(),
                    fmt(r.eval_std).c_str(), fmt(r.best_value).c_str(),
                    fmt(r.diagnostics[learn::kEssMean], "%.2f").c_str(),
                    fmt(r.diagnostics[learn::kEssMin], "%.2f").c_str(), fell);
      progress.printAbove(line);
    }
    std::fflush(stdout);
  };
  // One call for the whole run (an evaluation's episodes then run beside the next iterations),
  // asked after every iteration whether to go on, so the progress line can follow the
  // iterations, and Ctrl-C stops between two iterations with everything saved.
  catchInterrupts();
  int sig = 0;
  const io::TrainingRun::End end = run->run(pool, o.steps, sink, [&](const learn::Learner& l) {
    progress.update(l);
    sig = interruptSignal();
    return sig == 0;
  });
  progress.finish();
  if (end == io::TrainingRun::End::Faults)
    throw InputError(run->faultMessage(env->lastFault()));
  if (end == io::TrainingRun::End::Stopped)
    throw Interrupted(sig, std::string(sig == SIGINT ? "interrupted" : "terminated") + " at " +
                               std::to_string(learner.envSteps()) + " of " +
                               std::to_string(o.steps) + " env steps; the run is saved in " +
                               o.out + ": continue it with the same command and --resume");
  if (!o.quiet)
    std::printf("done: %llu env steps (+%llu evaluation), wrote %s, %s, %s\n",
                static_cast<unsigned long long>(learner.envSteps()),
                static_cast<unsigned long long>(learner.evalSteps()),
                run->curvePath().string().c_str(), run->policyPath().string().c_str(),
                run->checkpointPath().string().c_str());
}

}  // namespace

// One flag per setting name over all methods, its help naming the methods that have it and
// their defaults; checked as the setting is (range, choices) when given.
void addSettingFlags(CLI::App& cmd, TrainOptions& o) {
  struct Seen {
    core::Field setting;
    std::string defaults;  // "ga-is 30, naive-ga 30"
  };
  std::vector<Seen> seen;
  for (const learn::MethodInfo& m : learn::methods())
    for (const core::Field& s : core::listFields(*m.defaults())) {
      auto it = std::find_if(seen.begin(), seen.end(), [&](const Seen& x) {
        return std::string(x.setting.spec.name) == s.spec.name;
      });
      const std::string d = m.name + " " + core::fieldText(s.value);
      if (it == seen.end())
        seen.push_back({s, d});
      else
        it->defaults += ", " + d;
    }
  o.settings.reserve(seen.size());  // the options keep pointers into it
  for (const Seen& x : seen) {
    o.settings.push_back({x.setting.spec.name, "", nullptr});
    TrainOptions::SettingFlag& f = o.settings.back();
    const core::FieldSpec& spec = x.setting.spec;
    CLI::Option* opt = cmd.add_option(flagOf(spec.name), f.value,
                                      std::string(spec.help) + " [default: " + x.defaults + "]");
    if (std::holds_alternative<std::string>(x.setting.value)) {
      opt->type_name("TEXT");
      if (!spec.choices.empty()) opt->check(CLI::IsMember(spec.choices));
    } else {
      opt->type_name(std::holds_alternative<int>(x.setting.value) ? "INT" : "FLOAT");
      opt->transform(fieldInRange(spec, std::holds_alternative<int>(x.setting.value)));
    }
    f.option = opt;
  }
}

void addTrainCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("train",
                         "Learn a policy (GA-IS, the naive GA, SGA, or the stock CMA-ES and xNES); "
                         "writes DIR/curve.csv, DIR/policy.json and DIR/checkpoint.bin");
  auto o = std::make_shared<TrainOptions>();
  cmd->add_option("--urdf", o->urdf, "URDF robot to train (Bullet crawler env)")
      ->transform(dataFile());
  cmd->add_flag("--toy", o->toy, "train on the analytic toy crawler instead of a URDF (testing)");
  addRobotFlags(*cmd, o->robot);
  addEnvFlags(*cmd, o->env);
  cmd->add_option("--method", o->method, "learning method")
      ->check(CLI::IsMember(learn::methodNames()))
      ->capture_default_str();
  addPolicyClassFlag(*cmd, o->policy_class);
  cmd->add_option("--steps", o->steps, "budget of charged env steps")
      ->required()
      ->transform(wholeInRange(1, learn::kMaxBudgetSteps));
  cmd->add_option("--seed", o->seed, "random seed (any 64-bit value; 0 is ordinary)")
      ->transform(unsignedInteger())
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--resume", o->resume,
                "continue the run checkpointed in --out up to --steps (the other flags as the run "
                "was started: its options.toml)")
      ->configurable(false);  // an action, not a setting: options.toml repeats the whole run
  addForceFlag(*cmd, o->force);
  cmd->add_option("--eval-every", o->eval_every, "env steps between evaluation records")
      ->transform(wholeInRange(1, learn::kMaxBudgetSteps))
      ->capture_default_str();
  cmd->add_option("--eval-episodes", o->eval_episodes, "E: evaluation episodes per record")
      ->transform(wholeInRange(1, learn::kMaxEvalEpisodes))
      ->capture_default_str();
  cmd->add_option("--eval-steps", o->eval_steps, "steps per evaluation episode")
      ->transform(wholeInRange(1, learn::kMaxEpisodeSteps))
      ->capture_default_str();
  cmd->add_option("--threads", o->threads,
                  "worker threads for the episodes of a generation and of an evaluation (the "
                  "results are the same for every value)")
      ->transform(wholeInRange(1, 1024))
      ->capture_default_str();
  addSettingFlags(*cmd, *o);
  cmd->add_flag("--quiet", o->quiet, "no progress lines");
  cmd->callback([o, cmd] { runTrain(*o, *cmd); });
}

}  // namespace crawler::app
