// `crawler eval`: run a saved policy (DIR/policy.json from `crawler train`) for K episodes of M
// steps and report its episode value (mean reward per step): mean, sample standard deviation,
// min, max. Actions are sampled from the policy by default, as the learner's evaluation records
// (curve.csv) do; --mean takes the mean action instead (then every CrawlerEnv episode is the same,
// the env being deterministic). With --out DIR: DIR/eval.json and DIR/options.toml.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/toy_env.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"
#include "crawler/core/random.hpp"
#include "policy_file.hpp"

namespace crawler::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvalOptions {
  std::string policy, urdf, out;
  int episodes = 30;
  int steps = 20;
  std::uint64_t seed = 0;
  bool mean = false;
  bool stochastic = false;
  bool quiet = false;
  bool force = false;
  RobotFlags robot;
};

void runEval(const EvalOptions& o, const CLI::App& cmd) {
  if (o.mean && o.stochastic) throw InputError("eval: --mean and --stochastic exclude each other");
  const PolicyFile pf = loadPolicyFile(o.policy);

  std::unique_ptr<env::Env> environment;
  std::string urdf;
  std::unique_ptr<policy::Policy> pol;
  if (pf.toy() && o.urdf.empty()) {
    environment = std::make_unique<env::ToyCrawlerEnv>();
    urdf = "(toy)";
    const policy::PolicyShape shape{environment->spaces().observation.size(),
                                    environment->spaces().action.size(), pf.shape.policy_class};
    if (!(pf.shape == shape))
      throw InputError(o.policy + ": policy for S = " + std::to_string(pf.shape.observation_size) +
                       ", J = " + std::to_string(pf.shape.action_size) +
                       ", but the toy env has S = " + std::to_string(shape.observation_size) +
                       ", J = " + std::to_string(shape.action_size));
    try {
      pol = pf.shape.make(pf.theta);
    } catch (const std::invalid_argument& e) {
      throw InputError(o.policy + ": " + e.what());
    }
  } else {
    urdf = resolvePolicyUrdf(o.policy, pf, o.urdf);
    auto model = loadRobot(urdf, replaySpec(o.robot, pf, o.policy));
    pol = policyForModel(pf, o.policy, *model, urdf);
    environment = std::make_unique<env::CrawlerEnv>(model, replayEnvConfig(pf, o.policy));
  }
  const fs::path dir(o.out);
  if (!o.out.empty()) prepareOutputFolder(o.out, "eval", false, false, o.force, commandInputs(cmd));

  // The protocol of Learner::evaluate (learn::runEpisodes), on the command's own stream.
  core::Rng rng(core::mixSeed(o.seed, core::stream::kEvalCommand));
  const learn::EpisodeValues run =
      learn::runEpisodes(*environment, *pol, o.episodes, o.steps, rng,
                         o.mean ? learn::Actions::Mean : learn::Actions::Sampled);
  const std::vector<double>& values = run.values;
  const std::uint64_t env_steps = run.env_steps;
  const int faulted = run.faulted;
  const int fell = run.fell;
  const double n = static_cast<double>(values.size());
  const double mean = run.mean();
  double sq = 0.0;
  for (double v : values) sq += (v - mean) * (v - mean);
  const double sd = values.size() > 1 ? std::sqrt(sq / (n - 1.0)) : 0.0;
  const double lo = *std::min_element(values.begin(), values.end());
  const double hi = *std::max_element(values.begin(), values.end());
  const std::string unit = environment->rewardUnit();
  const char* mode = o.mean ? "mean action" : "sampled actions";

  if (!o.quiet) {
    std::printf("eval %s on %s: %d episodes x %d steps, %s, seed %llu\n", o.policy.c_str(),
                environment->describe().c_str(), o.episodes, o.steps, mode,
                static_cast<unsigned long long>(o.seed));
    std::printf(
        "episode value (mean reward per step): mean %.4f %s, sd %.4f (sample, n = %d), "
        "min %.4f, max %.4f\n",
        mean, unit.c_str(), sd, o.episodes, lo, hi);
    std::printf("env steps %llu (%d faulted episode%s%s%s)",
                static_cast<unsigned long long>(env_steps), faulted, faulted == 1 ? "" : "s",
                faulted > 0 ? "; last: " : "", faulted > 0 ? environment->lastFault().c_str() : "");
    if (fell > 0) std::printf("; %d fell over (--max-tilt), worth 0", fell);
    if (pf.final_eval_mean)
      std::printf("; training's last evaluation %.4f +- %.4f %s", *pf.final_eval_mean,
                  pf.final_eval_std.value_or(std::nan("")), unit.c_str());
    std::printf("\n");
  }
  if (!o.out.empty()) {
    json j{{"command", "eval"},
           {"policy", o.policy},
           {"urdf", urdf},
           {"env", environment->describe()},
           {"trained_on", pf.env.empty() ? json(nullptr) : json(pf.env)},
           {"unit", unit},
           {"mode", o.mean ? "mean" : "sampled"},
           {"seed", o.seed},
           {"episodes", o.episodes},
           {"episode_steps", o.steps},
           {"mean", mean},
           {"std", sd},
           {"min", lo},
           {"max", hi},
           {"env_steps", env_steps},
           {"faulted_episodes", faulted},
           {"fell_episodes", fell},
           {"values", values},
           {"options", optionsJson(cmd)},
           {"command_line", commandLine()},
           {"version", programVersion()}};
    writeTextAtomic(dir / "eval.json", j.dump(2) + "\n");
    writeOptionsFile(dir, cmd);
    if (!o.quiet) std::printf("wrote %s\n", (dir / "eval.json").string().c_str());
  }
  if (learn::mostFaulted(std::uint64_t(faulted), std::uint64_t(o.episodes)))
    throw InputError(learn::faultMessage(urdf, std::uint64_t(faulted), std::uint64_t(o.episodes),
                                  "episodes", environment->lastFault()));
}

}  // namespace

void addEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "eval",
      "Run a saved policy (DIR/policy.json) for K episodes and print the mean, sample sd, min "
      "and max of its episode value (mean reward per step)");
  auto o = std::make_shared<EvalOptions>();
  cmd->add_option("--policy", o->policy, "policy file written by `crawler train` (DIR/policy.json)")
      ->required()
      ->transform(dataFile());
  cmd->add_option(
      "--urdf", o->urdf,
      "URDF robot (default: the one the policy file names, as given to `crawler train`: "
      "relative to the current folder, else to the policy file's folder)")
      ->transform(dataFile());
  addRobotFlags(*cmd, o->robot);
  cmd->add_option("--episodes", o->episodes, "K: episodes")
      ->transform(wholeInRange(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--steps", o->steps, "M: steps (decisions) per episode")
      ->transform(wholeInRange(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the episodes' reset seeds and action noise")
      ->transform(unsignedInteger())
      ->capture_default_str();
  cmd->add_flag("--mean", o->mean,
                "take the policy's mean action (default: sample actions, as training's "
                "evaluation records do)");
  cmd->add_flag("--stochastic", o->stochastic, "sample actions from the policy (the default)");
  cmd->add_option("--out", o->out, "also write DIR/eval.json and DIR/options.toml");
  addForceFlag(*cmd, o->force);
  cmd->add_flag("--quiet", o->quiet, "no summary lines");
  cmd->callback([o, cmd] { runEval(*o, *cmd); });
}

}  // namespace crawler::app
