// `crawler search`: the long direct searches behind the reference lines of Figure 5, seeded and
// budgeted like `crawler train`; both spaces run CEM's one round (learn/search.hpp's CemState).
//   --space policy: a name for `crawler train --method cem` over the paper's policy class (theta
//     of a SigmoidGaussianPolicy; learn/methods/cem.hpp), each candidate valued by E sampled
//     episodes of M steps from reset, the run evaluated at its start and its end with
//     --final-episodes episodes of the final mean: that value is the class ceiling. Writes the
//     train run folder (DIR/policy.json, which `eval` and `render` take, DIR/curve.csv,
//     DIR/checkpoint.bin).
//   --space gait: learn::crossEntropySearch over K keyframes of J targets in [0,1], each
//     candidate run as a keyframe gait (optionally with truncated-normal noise on its targets),
//     the final mean and the best of the last elite re-valued at the end: its best is the
//     hand-made reference gait. Writes DIR/gait.gait (the format of `crawler gait`).
// Both write DIR/search.csv (one row per round), DIR/search.json (result, settings, seed) and
// DIR/options.toml, and run their episodes on --threads (the same results for every number).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/io/settings_json.hpp"
#include "crawler/io/training_run.hpp"
#include "crawler/learn/methods/cem.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/learn/search.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "policy_file.hpp"

namespace crawler::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct SearchOptions {
  std::string urdf = "robots/crawler.urdf";
  std::string space = "policy";
  std::string policy_class = "sigmoid-gaussian";
  RobotFlags robot;
  EnvFlags env;
  std::uint64_t steps = 300000;
  std::uint64_t seed = 0;
  std::string out;
  int keyframes = 4;
  int population = 40;
  double elite = 0.2;
  double init_stddev = 0.0;  // 0: the space's default (policy 5.0, gait 0.3)
  int episodes = 0;          // 0: the space's default (policy 5, gait 1 without noise, else 5)
  int episode_steps = 20;
  double noise = 0.0;
  int final_episodes = 200;
  int threads = 1;
  bool quiet = false;
  bool force = false;
};

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// What both spaces share: the robot, its env and a pool of them, the csv of rounds.
struct SearchSetup {
  std::shared_ptr<const robot::RobotModel> model;
  env::CrawlerEnvConfig env_settings;
  std::unique_ptr<env::CrawlerEnv> environment;
  std::unique_ptr<learn::EnvPool> pool;
  int S = 0, J = 0;
  std::ostringstream csv;
  int rounds_written = 0;

  // A round's row and, every 10 rounds, a line (once: a round already written is skipped).
  void addRound(const learn::CemRound& r, bool quiet) {
    if (r.round <= rounds_written) return;
    rounds_written = r.round;
    csv << r.round << ',' << r.env_steps << ',' << num(r.best) << ',' << num(r.elite_mean) << ','
        << num(r.population_mean) << ',' << num(r.stddev_mean) << '\n';
    if (!quiet && (r.round % 10 == 0))
      std::printf("round %d  steps %llu  elite mean %.3f  best %.3f  sd %.3f\n", r.round,
                  static_cast<unsigned long long>(r.env_steps), r.elite_mean, r.best,
                  r.stddev_mean);
    std::fflush(stdout);
  }
};

json summaryOf(const SearchOptions& o, const SearchSetup& s, double init_stddev, int episodes,
               int final_episodes) {
  return json{{"space", o.space},
              {"urdf", o.urdf},
              {"env", s.environment->describe()},
              {"seed", o.seed},
              {"budget", o.steps},
              {"env_steps", 0},
              {"rounds", 0},
              {"population", o.population},
              {"elite_fraction", o.elite},
              {"init_stddev", init_stddev},
              {"episodes_per_candidate", episodes},
              {"episode_steps", o.episode_steps},
              {"final_episodes", final_episodes},
              {"best_value", 0.0},
              {"unit", s.environment->rewardUnit()}};
}

json parametersOf(const Eigen::VectorXd& x) {
  json params = json::array();
  for (Eigen::Index k = 0; k < x.size(); ++k) params.push_back(x[k]);
  return params;
}

// --space policy: `crawler train --method cem`, evaluated at its start and its end.
void searchPolicy(const SearchOptions& o, const CLI::App& cmd, SearchSetup& s) {
  const policy::PolicyShape shape{s.S, s.J, &policyClassOf(o.policy_class)};
  const int episodes = o.episodes > 0 ? o.episodes : 5;
  learn::LearnerConfig config("cem");
  auto& cem = config.settingsAs<learn::CemSettings>();
  cem.population = o.population;
  cem.elite_fraction = o.elite;
  if (o.init_stddev > 0.0) cem.init_stddev = o.init_stddev;
  cem.episodes = episodes;
  cem.episode_steps = o.episode_steps;
  config.eval.every = o.steps;  // a record at the start and at the end only
  config.eval.episodes = o.final_episodes;
  config.eval.episode_steps = o.episode_steps;
  io::RunSubject subject;
  subject.urdf = fs::absolute(o.urdf).lexically_normal().string();
  subject.env_description = s.environment->describe();
  subject.robot = robotSpec(o.robot);
  subject.env_config = io::fieldsToJson(s.env_settings);
  std::optional<io::TrainingRun> run;
  try {
    config.validate();
    run.emplace(io::TrainingRun::start(o.out, config, shape, o.seed, o.steps, subject));
    prepareOutputFolder(o.out, "search", false, false, o.force, commandInputs(cmd));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const io::TrainingRun::End end =
      run->run(*s.pool, o.steps, {}, [&](const learn::Learner& l) {
        s.addRound(l.algorithmAs<learn::Cem>().state().lastRound(), o.quiet);
        return true;
      });
  if (end == io::TrainingRun::End::Faults)
    throw InputError(run->faultMessage(s.environment->lastFault()));
  const learn::Learner& learner = run->learner();
  // the last round's row (the progress callback is asked between rounds, not after the last)
  s.addRound(learner.algorithmAs<learn::Cem>().state().lastRound(), o.quiet);
  const fs::path dir(o.out);
  writeTextAtomic(dir / "search.csv", s.csv.str());
  const double best_value = learner.records().back().eval_mean;
  const Eigen::VectorXd best = learner.bestParameters();
  // policy.json as the run wrote it, with what search found
  PolicyFile pf = io::policyFileOf(learner, subject.urdf, subject.env_description);
  pf.robot = subject.robot;
  pf.env_config = subject.env_config;
  io::writePolicyFile(run->policyPath(), pf, &learner,
                      {{"found_by", "crawler search"},
                       {"best_value", best_value},
                       {"env_steps", learner.envSteps()}});
  json summary = summaryOf(o, s, cem.init_stddev, episodes, o.final_episodes);
  summary["method"] = "cem";
  summary["env_steps"] = learner.envSteps();
  summary["rounds"] = learner.iterations();
  summary["best_value"] = best_value;
  summary["eval_env_steps"] = learner.evalSteps();
  core::Rng rng(core::mixSeed(o.seed, core::stream::kSearchCheck));
  const auto mean_run = learn::runEpisodes(*s.environment, *shape.make(best), 1, o.episode_steps,
                                           rng, learn::Actions::Mean);
  summary["mean_action_value"] = mean_run.mean();
  summary["parameters"] = parametersOf(best);
  writeTextAtomic(dir / "search.json", summary.dump(2) + "\n");
  writeOptionsFile(dir, cmd);
  std::printf("search policy: best %.4f %s after %llu env steps (%llu rounds); wrote %s\n",
              best_value, s.environment->rewardUnit().c_str(),
              static_cast<unsigned long long>(learner.envSteps()),
              static_cast<unsigned long long>(learner.iterations()),
              run->policyPath().string().c_str());
}

// --space gait: learn::crossEntropySearch over keyframes, each round's runs on the pool.
void searchGait(const SearchOptions& o, const CLI::App& cmd, SearchSetup& s) {
  const int J = s.J;
  learn::CemConfig cem;
  cem.population = o.population;
  cem.elite_fraction = o.elite;
  cem.init_stddev = o.init_stddev > 0.0 ? o.init_stddev : 0.3;
  cem.extra_stddev = 0.05;
  cem.lower = 0.0;
  cem.upper = 1.0;
  const int episodes = o.episodes > 0 ? o.episodes : (o.noise > 0.0 ? 5 : 1);
  const int final_episodes = o.noise > 0.0 ? o.final_episodes : 1;
  cem.candidate_steps =
      static_cast<std::uint64_t>(episodes) * static_cast<std::uint64_t>(o.episode_steps);
  cem.final_steps =
      static_cast<std::uint64_t>(final_episodes) * static_cast<std::uint64_t>(o.episode_steps);
  try {
    cem.validate();
    // --steps is a hard cap (issue 23): refused before any work when one round does not fit
    if (o.steps < learn::cemMinimumBudget(cem))
      throw std::invalid_argument("--steps " + std::to_string(o.steps) + " does not cover " +
                                  learn::describeCemMinimum(cem));
    prepareOutputFolder(o.out, "search", false, false, o.force, commandInputs(cmd));
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const learn::CemResult result = learn::crossEntropySearch(
      cem, Eigen::VectorXd::Constant(o.keyframes * J, 0.5),
      learn::gaitObjective(*s.pool, J, episodes, final_episodes, o.episode_steps, o.noise), o.steps,
      o.seed,
      [&](const learn::CemRound& r) { s.addRound(r, o.quiet); });
  const fs::path dir(o.out);
  writeTextAtomic(dir / "search.csv", s.csv.str());

  // the winner's value exactly and with the policy's noise
  json summary = summaryOf(o, s, cem.init_stddev, episodes, final_episodes);
  summary["env_steps"] = result.env_steps;
  summary["rounds"] = result.rounds.size();
  summary["best_value"] = result.best_value;
  std::ostringstream g;
  g << "# Keyframe gait of " << o.urdf << ": " << J << " servo targets in [0,1] per line.\n"
    << "# Found by `crawler search --space gait --keyframes " << o.keyframes << " --steps "
    << o.steps << " --seed " << o.seed << (o.noise > 0 ? " --noise " + num(o.noise) : "")
    << "` (cross-entropy method);\n# value " << num(result.best_value) << ' '
    << s.environment->rewardUnit() << " over " << o.episode_steps << "-step runs from reset.\n"
    << "robot " << s.model->name() << "\n";
  for (Eigen::Index k = 0; k < o.keyframes; ++k) {
    for (int a = 0; a < J; ++a) g << (a ? " " : "") << num(result.best[k * J + a]);
    g << '\n';
  }
  writeTextAtomic(dir / "gait.gait", g.str());
  const env::KeyframeGait gait = learn::gaitFromVector(result.best, J);
  core::Rng rng(core::mixSeed(o.seed, core::stream::kSearchCheck));
  const auto noisy =
      learn::runGaitEpisodes(*s.pool, gait, o.final_episodes, o.episode_steps, 0.1, rng);
  const auto exact = learn::runGaitEpisodes(*s.pool, gait, 1, o.episode_steps, 0.0, rng);
  summary["exact_value"] = exact.mean();
  summary["exact_speed_cm_per_s"] =
      exact.sim_seconds > 0 ? exact.mean() * o.episode_steps / exact.sim_seconds : 0.0;
  summary["value_with_noise_0.1"] = noisy.mean();
  summary["keyframes"] = parametersOf(result.best);
  summary["parameters"] = parametersOf(result.best);
  writeTextAtomic(dir / "search.json", summary.dump(2) + "\n");
  writeOptionsFile(dir, cmd);
  std::printf("search gait: best %.4f %s after %llu env steps (%zu rounds); wrote %s\n",
              result.best_value, s.environment->rewardUnit().c_str(),
              static_cast<unsigned long long>(result.env_steps), result.rounds.size(),
              (dir / "gait.gait").string().c_str());
}

void runSearch(const SearchOptions& o, const CLI::App& cmd) {
  SearchSetup s;
  s.model = loadRobot(dataPath(o.urdf), robotSpec(o.robot));
  s.env_settings = envConfigFrom(o.env);
  s.environment = std::make_unique<env::CrawlerEnv>(s.model, s.env_settings);
  const env::EnvFactory make = [model = s.model, settings = s.env_settings] {
    return std::make_unique<env::CrawlerEnv>(model, settings);
  };
  s.pool = std::make_unique<learn::EnvPool>(*s.environment, make, o.threads);
  s.S = s.environment->spaces().observation.size();
  s.J = s.environment->spaces().action.size();
  s.csv << "# crawler search --space " << o.space << " on " << o.urdf << ", seed " << o.seed
        << ", budget " << o.steps << " env steps\n"
        << "round,env_steps,best,elite_mean,population_mean,stddev_mean\n";
  if (o.space == "policy")  // else "gait" (CLI11 checks the choice)
    searchPolicy(o, cmd, s);
  else
    searchGait(o, cmd, s);
}

}  // namespace

void addSearchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "search", "Long direct search (cross-entropy method) over the policy class or over "
                "keyframe gaits: the reference lines of the experiments");
  auto o = std::make_shared<SearchOptions>();
  cmd->add_option("--urdf", o->urdf, "URDF file")->capture_default_str()
      ->transform(dataFile());
  addRobotFlags(*cmd, o->robot);
  addEnvFlags(*cmd, o->env);
  addPolicyClassFlag(*cmd, o->policy_class);
  cmd->add_option("--space", o->space, "policy (the paper's policy class) or gait (keyframes)")
      ->capture_default_str()
      ->check(CLI::IsMember({"policy", "gait"}));
  cmd->add_option("--steps", o->steps, "budget of env steps")
      ->capture_default_str()
      ->transform(wholeInRange(1, 1e9));
  cmd->add_option("--seed", o->seed, "random seed")
      ->transform(unsignedInteger())->capture_default_str();
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--keyframes", o->keyframes, "gait: keyframes per cycle")
      ->capture_default_str()
      ->transform(wholeInRange(1, 32));
  cmd->add_option("--population", o->population, "candidates per round")
      ->capture_default_str()
      ->transform(wholeInRange(2, 100000));
  cmd->add_option("--elite", o->elite, "elite fraction")->capture_default_str()->transform(realInRange(0.01, 1.0));
  cmd->add_option("--init-stddev", o->init_stddev,
                  "initial search spread (0: policy 5.0, gait 0.3)")
      ->capture_default_str()
      ->transform(realInRange(0.0, 100.0));
  cmd->add_option("--episodes", o->episodes,
                  "episodes per candidate (0: 5, or 1 for a gait without noise)")
      ->capture_default_str()
      ->transform(wholeInRange(0, 100000));
  cmd->add_option("--episode-steps", o->episode_steps, "decisions per episode")
      ->capture_default_str()
      ->transform(wholeInRange(1, 100000));
  cmd->add_option("--noise", o->noise, "gait: sd of truncated-normal noise on its targets")
      ->capture_default_str()
      ->transform(realInRange(0.0, 1.0));
  cmd->add_option("--final-episodes", o->final_episodes, "episodes re-valuing the finalists")
      ->capture_default_str()
      ->transform(wholeInRange(1, 1000000));
  cmd->add_option("--threads", o->threads,
                  "worker threads for a round's episodes (the results are the same for every "
                  "value)")
      ->transform(wholeInRange(1, 1024))
      ->capture_default_str();
  addForceFlag(*cmd, o->force);
  cmd->add_flag("--quiet", o->quiet, "no progress lines");
  cmd->callback([o, cmd] { runSearch(*o, *cmd); });
}

}  // namespace crawler::app
