// `crawler search`: the long direct searches behind the reference lines of Figure 5, seeded and
// budgeted like `crawler train`.
//   --space policy: the cross-entropy method over the paper's policy class (theta of a
//     SigmoidGaussianPolicy), each candidate valued by the evaluation protocol (sampled actions, E
//     episodes of M steps from reset): its best is the class ceiling. Writes DIR/policy.json
//     (the format of `crawler train`, so `eval` and `render` take it).
//   --space gait: the cross-entropy method over K keyframes of J targets in [0,1], each candidate
//     run as a keyframe gait (optionally with truncated-normal noise on its targets): its best is
//     the hand-made reference gait. Writes DIR/gait.gait (the format of `crawler gait`).
// Both write DIR/search.csv (one row per round), DIR/search.json (result, settings, seed) and
// DIR/options.toml.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/io/settings_json.hpp"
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
  bool quiet = false;
  bool force = false;
};

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void runSearch(const SearchOptions& o, const CLI::App& cmd) {
  const bool policy_space = o.space == "policy";  // else "gait" (CLI11 checks the choice)
  auto model = loadRobot(dataPath(o.urdf), robotSpec(o.robot));
  const env::CrawlerEnvConfig env_settings = envConfigFrom(o.env);
  env::CrawlerEnv environment(model, env_settings);
  const int S = environment.spaces().observation.size(), J = environment.spaces().action.size();
  const policy::PolicyShape shape{S, J, &policyClassOf(o.policy_class)};

  learn::CemConfig cem;
  cem.population = o.population;
  cem.elite_fraction = o.elite;
  cem.init_stddev = o.init_stddev > 0.0 ? o.init_stddev : (policy_space ? 5.0 : 0.3);
  cem.extra_stddev = policy_space ? 0.5 : 0.05;
  if (!policy_space) {
    cem.lower = 0.0;
    cem.upper = 1.0;
  }
  const int episodes = o.episodes > 0 ? o.episodes : (policy_space || o.noise > 0.0 ? 5 : 1);
  const int final_episodes = policy_space || o.noise > 0.0 ? o.final_episodes : 1;
  cem.candidate_steps = static_cast<std::uint64_t>(episodes) * static_cast<std::uint64_t>(o.episode_steps);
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
  const Eigen::Index dim = policy_space ? shape.parameterCount() : o.keyframes * J;
  const Eigen::VectorXd init = policy_space ? Eigen::VectorXd::Zero(dim)
                                            : Eigen::VectorXd::Constant(dim, 0.5);

  learn::SearchObjective objective;
  if (policy_space) {
    objective = [&](const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps, bool fin) {
      const auto r = learn::runEpisodes(environment, *shape.make(x), fin ? final_episodes : episodes,
                                        o.episode_steps, rng);
      steps += r.env_steps;
      return r.mean();
    };
  } else {
    objective = [&](const Eigen::VectorXd& x, core::Rng& rng, std::uint64_t& steps, bool fin) {
      const auto r = learn::runGaitEpisodes(environment, learn::gaitFromVector(x, J),
                                            fin ? final_episodes : episodes, o.episode_steps,
                                            o.noise, rng);
      steps += r.env_steps;
      return r.mean();
    };
  }

  const fs::path dir(o.out);
  std::ostringstream csv;
  csv << "# crawler search --space " << o.space << " on " << o.urdf << ", seed " << o.seed
      << ", budget " << o.steps << " env steps\n"
      << "round,env_steps,best,elite_mean,population_mean,stddev_mean\n";
  const learn::CemResult result = learn::crossEntropySearch(
      cem, init, objective, o.steps, o.seed, [&](const learn::CemRound& r) {
        csv << r.round << ',' << r.env_steps << ',' << num(r.best) << ',' << num(r.elite_mean)
            << ',' << num(r.population_mean) << ',' << num(r.stddev_mean) << '\n';
        if (!o.quiet && (r.round % 10 == 0))
          std::printf("round %d  steps %llu  elite mean %.3f  best %.3f  sd %.3f\n", r.round,
                      static_cast<unsigned long long>(r.env_steps), r.elite_mean, r.best,
                      r.stddev_mean);
        std::fflush(stdout);
      });
  writeTextAtomic(dir / "search.csv", csv.str());

  // the winner's value under the evaluation protocol and, for a gait, with the policy's noise
  json summary{{"space", o.space},
               {"urdf", o.urdf},
               {"env", environment.describe()},
               {"seed", o.seed},
               {"budget", o.steps},
               {"env_steps", result.env_steps},
               {"rounds", result.rounds.size()},
               {"population", o.population},
               {"elite_fraction", o.elite},
               {"init_stddev", cem.init_stddev},
               {"episodes_per_candidate", episodes},
               {"episode_steps", o.episode_steps},
               {"final_episodes", final_episodes},
               {"best_value", result.best_value},
               {"unit", environment.rewardUnit()}};
  json params = json::array(), hex = json::array();
  for (Eigen::Index k = 0; k < result.best.size(); ++k) {
    params.push_back(result.best[k]);
    hex.push_back(hexDouble(result.best[k]));
  }
  if (policy_space) {
    // the policy file's one format (io::writePolicyFile), with the robot and env it was found in
    PolicyFile pf;
    pf.shape = shape;
    pf.theta = result.best;
    pf.urdf = o.urdf;
    pf.env = environment.describe();
    pf.seed = o.seed;
    pf.robot = robotSpec(o.robot);
    pf.env_config = io::fieldsToJson(env_settings);
    io::writePolicyFile(dir / "policy.json", pf, nullptr,
                        {{"found_by", "crawler search"},
                         {"best_value", result.best_value},
                         {"env_steps", result.env_steps}});
    core::Rng rng(core::mixSeed(o.seed, core::stream::kSearchCheck));
    const auto mean_run = learn::runEpisodes(environment, *shape.make(result.best), 1,
                                             o.episode_steps, rng, learn::Actions::Mean);
    summary["mean_action_value"] = mean_run.mean();
  } else {
    std::ostringstream g;
    g << "# Keyframe gait of " << o.urdf << ": " << J << " servo targets in [0,1] per line.\n"
      << "# Found by `crawler search --space gait --keyframes " << o.keyframes << " --steps "
      << o.steps << " --seed " << o.seed << (o.noise > 0 ? " --noise " + num(o.noise) : "")
      << "` (cross-entropy method);\n# value " << num(result.best_value) << ' '
      << environment.rewardUnit() << " over " << o.episode_steps << "-step runs from reset.\n"
      << "robot " << model->name() << "\n";
    for (Eigen::Index k = 0; k < o.keyframes; ++k) {
      for (int a = 0; a < J; ++a) g << (a ? " " : "") << num(result.best[k * J + a]);
      g << '\n';
    }
    writeTextAtomic(dir / "gait.gait", g.str());
    const env::KeyframeGait gait = learn::gaitFromVector(result.best, J);
    core::Rng rng(core::mixSeed(o.seed, core::stream::kSearchCheck));
    const auto noisy = learn::runGaitEpisodes(environment, gait, o.final_episodes,
                                              o.episode_steps, 0.1, rng);
    const auto exact = learn::runGaitEpisodes(environment, gait, 1, o.episode_steps, 0.0, rng);
    summary["exact_value"] = exact.mean();
    summary["exact_speed_cm_per_s"] =
        exact.sim_seconds > 0 ? exact.mean() * o.episode_steps / exact.sim_seconds : 0.0;
    summary["value_with_noise_0.1"] = noisy.mean();
    summary["keyframes"] = params;
  }
  summary["parameters"] = params;
  writeTextAtomic(dir / "search.json", summary.dump(2) + "\n");
  writeOptionsFile(dir, cmd);
  std::printf("search %s: best %.4f %s after %llu env steps (%zu rounds); wrote %s\n",
              o.space.c_str(), result.best_value, environment.rewardUnit().c_str(),
              static_cast<unsigned long long>(result.env_steps), result.rounds.size(),
              (dir / (policy_space ? "policy.json" : "gait.gait")).string().c_str());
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
  addForceFlag(*cmd, o->force);
  cmd->add_flag("--quiet", o->quiet, "no progress lines");
  cmd->callback([o, cmd] { runSearch(*o, *cmd); });
}

}  // namespace crawler::app
