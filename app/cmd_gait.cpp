// `crawler gait`: drive a robot with a hand-made keyframe gait and report how far it went.
// The reference line every learned gait is compared with.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "crawler/core/stats.hpp"
#include "crawler/env/crawler_env.hpp"
#include "crawler/env/episode.hpp"
#include "crawler/env/keyframe_gait.hpp"
#include "crawler/learn/search.hpp"

namespace crawler::app {

void addGaitCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("gait", "Run a hand-made keyframe gait and print how far the "
                                         "body went");
  struct Options {
    std::string urdf = "robots/crawler.urdf";
    std::string gait = "assets/gaits/crawler.gait";
    int steps = 80;
    bool mirrored = false;
    double noise = 0.0;
    int episodes = 30;
    std::uint64_t seed = 0;
    bool trace = false;
    RobotFlags robot;
    EnvFlags env;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--urdf", o->urdf, "URDF file")->capture_default_str()
      ->transform(dataFile());
  addRobotFlags(*cmd, o->robot);
  addEnvFlags(*cmd, o->env);
  cmd->add_option("--gait", o->gait, "keyframe file: one action per line, values in [0,1]")
      ->capture_default_str()
      ->transform(dataFile());
  cmd->add_option("--steps", o->steps, "environment steps (decisions)")
      ->capture_default_str()
      ->transform(wholeInRange(1, 1000000));
  cmd->add_flag("--mirrored", o->mirrored, "play the keyframes in reverse order");
  cmd->add_option("--noise", o->noise,
                  "also run it with truncated-normal noise of this sd on every target (the "
                  "policy's sigma floor is 0.1): mean over --episodes runs")
      ->capture_default_str()
      ->transform(realInRange(0.0, 1.0));
  cmd->add_option("--episodes", o->episodes, "runs with --noise")
      ->capture_default_str()
      ->transform(wholeInRange(1, 1000000));
  cmd->add_option("--seed", o->seed, "seed of the noise")
      ->transform(unsignedInteger())->capture_default_str();
  cmd->add_flag("--trace", o->trace,
                "one line per step of the exact run: action, why it ended, observation, reward");
  cmd->callback([o] {
    o->urdf = dataPath(o->urdf);  // the default robots/crawler.urdf from any folder
    auto model = loadRobot(o->urdf, robotSpec(o->robot));
    env::KeyframeGait gait = [&] {
      try {
        env::KeyframeGait g = env::KeyframeGait::load(o->gait);
        g.checkRobot(model->name(), model->actionSize(), o->gait, o->urdf);
        return g;
      } catch (const std::invalid_argument& e) {
        throw InputError(e.what());
      }
    }();
    if (o->mirrored) gait = gait.mirrored();
    env::CrawlerEnv env(model, envConfigFrom(o->env));
    // One exact run from reset(0); --trace prints each of its steps as it happens.
    struct Trace final : env::EpisodeObserver {
      const env::CrawlerEnv* env = nullptr;
      bool print = false;
      Eigen::Vector3d start = Eigen::Vector3d::Zero();
      void started(const Eigen::VectorXd&) override { start = env->bodyPosition(); }
      bool stepped(int k, const Eigen::VectorXd&, const Eigen::VectorXd& a,
                   const env::StepResult& r) override {
        if (!print) return true;
        std::printf("step %3d  action", k);
        for (Eigen::Index i = 0; i < a.size(); ++i) std::printf(" %.3f", a[i]);
        std::printf("  %-13s obs", env::toString(r.end));
        for (Eigen::Index i = 0; i < r.observation.size(); ++i) std::printf(" %.3f", r.observation[i]);
        std::printf("  %+7.3f %s in %.3f s\n", r.reward, env->rewardUnit().c_str(), r.sim_seconds);
        return true;
      }
    } trace;
    trace.env = &env;
    trace.print = o->trace;
    const env::GaitRun run = env::runGait(env, gait, o->steps, 0, &trace);
    const Eigen::Vector3d start = trace.start;
    const Eigen::Vector3d moved = env.bodyPosition() - start;
    std::printf("%s with %s%s: %d steps, %.2f s simulated, %llu substeps\n", o->urdf.c_str(),
                o->gait.c_str(), o->mirrored ? " (mirrored)" : "", run.steps, run.sim_seconds,
                static_cast<unsigned long long>(env.totalSubsteps()));
    std::printf("body moved %+.1f cm forward (x), %+.1f cm sideways (y); mean reward %.3f %s\n",
                100.0 * moved.x(), 100.0 * moved.y(), run.mean_reward, env.rewardUnit().c_str());
    std::printf("speed %.2f cm per simulated second\n",
                run.sim_seconds > 0 ? 100.0 * moved.x() / run.sim_seconds : 0.0);
    if (run.faulted)
      throw InputError(o->urdf + ": the physics blew up at step " + std::to_string(run.steps) +
                       " of " + std::to_string(o->steps) +
                       " (non-finite or runaway state): the distance above means nothing; check "
                       "the URDF's masses, inertias, limits and efforts");
    if (o->noise > 0.0) {
      core::Rng rng(core::mixSeed(o->seed, core::stream::kGaitNoise));
      const learn::GaitValues noisy =
          learn::runGaitEpisodes(env, gait, o->episodes, o->steps, o->noise, rng);
      std::printf("with noise sd %.3g on its targets: mean reward %.3f %s (sd %.3f over %d runs)\n",
                  o->noise, noisy.mean(), env.rewardUnit().c_str(),
                  core::sampleStddev(noisy.values, noisy.mean()),
                  o->episodes);
    }
  });
}

}  // namespace crawler::app
