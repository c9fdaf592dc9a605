// `crawler experiment`: the paper's comparison (Figures 5 and 6) as seeded runs in parallel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <thread>
#include <string>
#include <vector>

#include "commands.hpp"
#include "crawler/core/output_manifest.hpp"
#include "crawler/experiment/experiment.hpp"
#ifdef CRAWLER_HAVE_MPI
#include "crawler/experiment/mpi_transport.hpp"
#endif


namespace crawler::app {

namespace fs = std::filesystem;

// A preset NAME is assets/experiments/NAME.json, looked up from the current folder first, then
// in the shipped assets (dataDir: the installed share/crawler, else the source tree).
std::string presetPath(const std::string& name) {
  for (const fs::path& dir : {fs::path("assets/experiments"), dataDir() / "assets" / "experiments"}) {
    const fs::path p = dir / (name + ".json");
    if (fs::exists(p)) return p.string();
  }
  std::string known;
  for (const fs::path& dir : {fs::path("assets/experiments"), dataDir() / "assets" / "experiments"}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".json") known += (known.empty() ? "" : ", ") + e.path().stem().string();
    break;
  }
  throw InputError("no experiment preset '" + name + "' (known: " + (known.empty() ? "none found" : known) + ")");
}

namespace {

// What one experiment found: runs, threshold, each method's final value and the speedups.
void printResult(const std::string& path, const experiment::ExperimentConfig& c,
                 const experiment::ExperimentResult& result, const std::string& out) {
  const std::string ranks =
      result.ranks > 1 ? " x " + std::to_string(result.ranks) + " ranks" : std::string();
  std::printf("experiment %s: %zu runs on %d %s%s in %.1f s -> %s\n", path.c_str(),
              result.runs.size(), result.jobs, result.jobs == 1 ? "job" : "jobs", ranks.c_str(),
              result.wall_seconds, out.c_str());
  const char* unit = result.reference.unit.c_str();
  auto value = [](const std::optional<double>& v) { return v ? std::to_string(*v) : std::string("-"); };
  const char* top = result.reference.ceiling_mean ? "class ceiling" : "hand gait";
  std::printf("threshold %.3f %s (%s; random policy %.3f, hand gait %s, class ceiling %s)\n",
              result.threshold, unit, c.threshold ? "given" : (std::string("from the ") + top).c_str(),
              result.reference.random_mean, value(result.reference.gait_mean).c_str(),
              value(result.reference.ceiling_mean).c_str());
  for (const auto& m : result.methods) {
    const std::string reach = m.steps_to_threshold
                                  ? "at " + std::to_string(*m.steps_to_threshold) + " env steps"
                                  : std::string("never within the budget");
    std::printf("  %-12s final %.3f ± %.3f %s; mean curve reaches the threshold %s (%d of %zu "
                "trials reach it)\n",
                m.name.c_str(), m.final_eval_mean, m.final_eval_std, unit, reach.c_str(),
                m.trials_reaching, m.trial_steps_to_threshold.size());
  }
  auto ratio2 = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return std::string(buf);
  };
  for (const experiment::Speedups& sp : result.speedups) {
    const char* a = sp.pair.method.c_str();
    const char* b = sp.pair.baseline.c_str();
    if (sp.speedup)
      std::printf("speedup %s vs %s (steps to threshold): %.2f\n", a, b, *sp.speedup);
    else if (sp.lower_bound)
      std::printf("speedup %s vs %s: %s never reaches the threshold, so at least %.2f\n", a, b,
                  b, *sp.lower_bound);
    if (!sp.trials.empty())
      std::printf(
          "per-trial speedup: median %s (%d of %zu trial pairs both reach the threshold)\n",
                  sp.trials_median ? ratio2(*sp.trials_median).c_str() : "-",
                  sp.trials_reaching_both, sp.trials.size());
    for (const auto& f : sp.by_fraction) {
      auto steps = [](const std::optional<std::uint64_t>& s) {
        return s ? std::to_string(*s) : std::string("never");
      };
      const std::string ratio =
          f.speedup               ? ratio2(*f.speedup)
          : f.speedup_lower_bound ? "at least " + ratio2(*f.speedup_lower_bound)
                                  : std::string("-");
      std::printf("  at %.2f of the way to the %s (%.3f %s): %s %s, %s %s env steps, "
                  "speedup %s\n",
                  f.fraction, top, f.threshold, unit, a, steps(f.method_steps).c_str(), b,
                  steps(f.baseline_steps).c_str(), ratio.c_str());
    }
  }
}

// The robots side by side: per robot its best GA-IS variant against the top reference and
// random search of its class.
void printSuite(const experiment::ExperimentSuite& suite,
                const std::vector<experiment::ExperimentResult>& results, const std::string& out) {
  const std::vector<experiment::SuiteRow> rows = experiment::suiteRows(suite, results);
  std::printf("robots compared: %s\n", (fs::path(out) / "robots.csv").c_str());
  for (const experiment::SuiteRow& best : experiment::bestGaIsRows(suite, rows)) {
    std::string line = "  " + best.robot + ": best GA-IS " + best.method + " " +
                       std::to_string(best.final_mean);
    if (best.fraction_of_top)
      line += ", " + std::to_string(int(std::lround(100.0 * *best.fraction_of_top))) + " % of the " +
              (best.class_ceiling ? "class ceiling" : "hand gait");
    if (best.ahead_se) {
      char buf[96];
      std::snprintf(buf, sizeof buf, ", %.1f SE %s %s", std::fabs(*best.ahead_se),
                    *best.ahead_se >= 0 ? "above" : "below", best.versus.c_str());
      line += buf;
    }
    std::printf("%s\n", line.c_str());
  }
}

}  // namespace

void addExperimentCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "experiment", "Run methods x trials in parallel and reproduce the paper's Figures 5 and 6");
  struct Options {
    std::string preset, config, out, urdf, gait, ceiling;
    double threshold = std::nan("");
    int trials = 0, jobs = 0;
    std::uint64_t steps = 0;
    std::vector<std::string> methods, robots;
    bool quiet = false;
    bool force = false;
    bool resume = false;
    RobotFlags robot;
  };
  auto o = std::make_shared<Options>();
  auto* preset = cmd->add_option("--preset", o->preset,
                                 "preset name in assets/experiments/ (figure5, quick, "
                                 "episode-length, is-variants, physics-120hz, figure5-random-search, robots)");
  cmd->add_option("--config", o->config, "experiment config file (JSON, as the presets; not the --options file)")->excludes(preset)
      ->transform(dataFile());
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--trials", o->trials, "override the number of trials")->transform(wholeInRange(1, 10000));
  cmd->add_option("--steps", o->steps, "override the env-step budget per run")->transform(wholeInRange(1, learn::kMaxBudgetSteps));
  cmd->add_option("--jobs", o->jobs, "worker threads (default: all cores)")->transform(wholeInRange(1, 1024));
  // a list is given as separate words or split at commas (--robots a,b), as users type it
  cmd->add_option("--methods", o->methods,
                  "run only these methods of the preset (separate words, or a,b)")
      ->delimiter(',');
  cmd->add_option("--robots", o->robots,
                  "run only these robots of a preset over several robots (\"robots\", e.g. the "
                  "robots preset; separate words, or a,b)")
      ->delimiter(',');
  cmd->add_option("--urdf", o->urdf,
                  "another robot (sizes come from the URDF); its reference gait is --gait, else "
                  "assets/gaits/NAME.gait when it exists")
      ->transform(dataFile());
  cmd->add_option("--gait", o->gait, "override the hand-made reference gait (keyframe file)")
      ->transform(dataFile());
  cmd->add_option("--ceiling", o->ceiling,
                  "override the class-ceiling reference (policy.json of crawler search --space "
                  "policy); the default threshold is then derived from it instead of the gait")
      ->transform(dataFile());
  cmd->add_option("--threshold", o->threshold,
                  "override the threshold (default: derived from the random policy and the class "
                  "ceiling, else the gait)")
      ->transform(realInRange(-1e12, 1e12));
  addRobotFlags(*cmd, o->robot);  // override the config's "robot" object, each given flag
  addForceFlag(*cmd, o->force);
  cmd->add_flag("--resume", o->resume,
                "continue the experiment in --out (the same preset and flags, or --config "
                "OUT/config.json): its finished runs are reused, only the missing ones run")
      ->configurable(false);  // an action, not a setting
  cmd->add_flag("--quiet", o->quiet, "no progress lines");
  cmd->callback([o, cmd] {
    if (o->preset.empty() && o->config.empty()) throw InputError("give --preset NAME or --config FILE");
    if (o->resume && o->force) throw InputError("--resume and --force exclude each other");
    const std::string path = o->config.empty() ? presetPath(o->preset) : o->config;
    experiment::ExperimentSuite suite = experiment::loadExperimentSuite(path);
    const bool several = !suite.robots.empty();
    if (several && !(o->urdf.empty() && o->gait.empty() && o->ceiling.empty()))
      throw InputError(path + ": runs " + std::to_string(suite.robots.size()) +
                       " robots, each with its own --urdf, --gait and --ceiling: choose among "
                       "them with --robots NAME...");
    if (!several && !o->robots.empty())
      throw InputError(path + ": runs one robot (no \"robots\"): --robots is for presets over "
                       "several, e.g. --preset robots");
    if (!o->robots.empty()) {
      const std::set<std::string> wanted(o->robots.begin(), o->robots.end());
      experiment::ExperimentSuite kept{suite.name, {}, {}};
      for (std::size_t k = 0; k < suite.robots.size(); ++k)
        if (wanted.count(suite.robots[k])) {
          kept.robots.push_back(suite.robots[k]);
          kept.configs.push_back(suite.configs[k]);
        }
      for (const auto& w : wanted)
        if (std::find(suite.robots.begin(), suite.robots.end(), w) == suite.robots.end())
          throw InputError(path + ": no robot '" + w + "' in this experiment");
      suite = kept;
    }
    for (experiment::ExperimentConfig& c : suite.configs) {
      if (o->trials) c.trials = o->trials;
      if (o->steps) c.steps = o->steps;
      {
        const io::RobotSpec given = robotSpec(o->robot);
        if (!given.package_paths.empty()) c.robot.package_paths = given.package_paths;
        if (!given.touch_links.empty()) c.robot.touch_links = given.touch_links;
        if (given.fixed_base) c.robot.fixed_base = given.fixed_base;
      }
      if (!o->urdf.empty()) {
        std::error_code ec;
        if (!fs::exists(o->urdf, ec)) throw InputError(o->urdf + ": URDF file not found");
        c.urdf = o->urdf;
        c.gait.clear();  // the preset's gait and ceiling belong to the preset's robot
        c.ceiling.clear();
        const fs::path own = dataDir() / "assets" / "gaits" / (fs::path(o->urdf).stem().string() + ".gait");
        if (o->gait.empty() && fs::exists(own)) c.gait = own.string();
      }
      if (!o->gait.empty()) c.gait = o->gait;
      if (!o->ceiling.empty()) c.ceiling = o->ceiling;
      if (!std::isnan(o->threshold)) c.threshold = o->threshold;
      if (c.gait.empty() && c.ceiling.empty() && !c.threshold)
        throw InputError(c.urdf + ": no reference gait for this robot: give --gait FILE, --ceiling FILE or --threshold T");
      if (!o->methods.empty()) {
        const std::set<std::string> wanted(o->methods.begin(), o->methods.end());
        std::vector<experiment::MethodSpec> kept;
        for (const auto& m : c.methods)
          if (wanted.count(m.name)) kept.push_back(m);
        for (const auto& w : wanted) {
          bool found = false;
          for (const auto& m : c.methods) found |= m.name == w;
          if (!found) throw InputError(path + ": no method '" + w + "' in this experiment");
        }
        c.methods = kept;
        if (!c.figure6.methods.empty()) {  // Figure 6 of the methods left, if any
          auto& f6 = c.figure6.methods;
          f6.erase(std::remove_if(f6.begin(), f6.end(),
                                  [&](const std::string& m) { return !wanted.count(m); }),
                   f6.end());
          if (f6.empty()) c.figure6.enabled = false;
        }
        if (c.speedup)  // the pairs of the methods left
          c.speedup->erase(std::remove_if(c.speedup->begin(), c.speedup->end(),
                                          [&](const experiment::SpeedupPair& p) {
                                            return !wanted.count(p.method) ||
                                                   !wanted.count(p.baseline);
                                          }),
                           c.speedup->end());
      }
      c.validate();  // the overrides above, before the folder is touched
    }
    // Under mpirun / srun the ranks share the runs (experiment::Transport); rank 0 owns the
    // output folder and every message.
    experiment::Transport* transport = nullptr;
#ifdef CRAWLER_HAVE_MPI
    std::unique_ptr<experiment::MpiTransport> mpi;
    if (experiment::MpiTransport::launched()) {
      mpi = std::make_unique<experiment::MpiTransport>();
      if (mpi->size() > 1) transport = mpi.get();
    }
#endif
    const bool root = !transport || transport->rank() == 0;
    const int jobs = o->jobs ? o->jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const bool quiet = o->quiet;
    bool created = false;
    const auto results = [&] {
      try {
        if (root) {
          created = prepareOutputFolder(o->out, "experiment", true, o->resume, o->force,
                                        commandInputs(*cmd)) == OutputFolder::Created;
          // DIR/options.toml: this command's options (the experiment itself is in
          // DIR/config.json).
          writeOptionsFile(o->out, *cmd);
        }
        const experiment::Progress say = [quiet](const std::string& line) {
          if (!quiet) std::fprintf(stderr, "%s\n", line.c_str());
        };
        if (several)
          return experiment::runExperimentSuite(suite, o->out, jobs, say, transport, o->resume);
        return std::vector<experiment::ExperimentResult>{experiment::runExperiment(
            suite.configs.front(), o->out, jobs, say, transport, o->resume)};
      } catch (...) {
        // an experiment that failed before any run leaves no folder of its own behind
        std::error_code rm;
        if (created && fs::is_directory(o->out, rm)) {
          std::size_t n = 0;
          for (const auto& e : fs::directory_iterator(o->out, rm))
            n += e.path().filename() != "options.toml" &&
                 e.path().filename() != crawler::core::kManifestName;
          if (n == 0) fs::remove_all(o->out, rm);
        }
#ifdef CRAWLER_HAVE_MPI
        if (transport) {
          // the other ranks would wait for this one for ever: say why, then end them all
          int code = 1;
          std::string why = "unknown error";
          try {
            throw;
          } catch (const InputError& e) {
            code = 2;
            why = e.what();
          } catch (const std::invalid_argument& e) {
            code = 2;
            why = e.what();
          } catch (const std::exception& e) {
            why = e.what();
          } catch (...) {
          }
          std::fprintf(stderr, "crawler: error: rank %d of %d: %s\n", transport->rank(),
                       transport->size(), why.c_str());
          std::fflush(stderr);
          mpi->abort(code);
        }
#endif
        throw;
      }
    }();
    if (results.front().worker) return;  // rank > 0: its runs went to rank 0
    for (std::size_t k = 0; k < results.size(); ++k)
      printResult(several ? path + " robot " + suite.robots[k] : path, suite.configs[k], results[k],
                  several ? (fs::path(o->out) / suite.robots[k]).string() : o->out);
    if (several) printSuite(suite, results, o->out);
  });
}

}  // namespace crawler::app
