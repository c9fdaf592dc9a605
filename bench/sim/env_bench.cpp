// Our env's cost over raw Bullet on the default crawler, measured in one run:
// the same recorded episodes (fresh world each, 20 random actions) replayed on bare Worlds
// and through CrawlerEnv; prints substeps/s of both, their ratio, and env decisions/s.
// Run: build/bench/sim/env_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>

#include "crawler/env/crawler_env.hpp"
#include "crawler/sim/world.hpp"

namespace {

using namespace crawler;

std::shared_ptr<const robot::RobotModel> model() {
  static const auto m = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  return m;
}

// One recorded run of CrawlerEnv under random actions: per episode, per step, the servo
// targets and the substeps the env took. Replaying it on bare Worlds repeats the same physics.
struct Trace {
  Eigen::Isometry3d start_pose;
  Eigen::VectorXd start_q;
  std::vector<std::vector<std::pair<Eigen::VectorXd, int>>> episodes;
  long substeps = 0;
};

const Trace& trace() {
  static const Trace t = [] {
    Trace out;
    env::CrawlerEnv e(model());
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto& m = *model();
    for (int episode = 0; episode < 50; ++episode) {
      e.reset(0);
      if (episode == 0) {
        out.start_pose = e.linkPoses()[static_cast<std::size_t>(m.rootLink())];
        out.start_q = e.jointPositions();
      }
      auto& steps = out.episodes.emplace_back();
      for (int k = 0; k < 20; ++k) {
        Eigen::VectorXd a(2), target(2);
        a << u(rng), u(rng);
        const env::StepResult r = e.step(a);
        for (int j = 0; j < 2; ++j) {
          const auto& joint = m.joints()[static_cast<std::size_t>(m.actuatedJoints()[static_cast<std::size_t>(j)])];
          target[j] = joint.lower + a[j] * (joint.upper - joint.lower);
        }
        steps.emplace_back(target, r.substeps);
        out.substeps += r.substeps;
      }
    }
    return out;
  }();
  return t;
}

// The same physics without the env: a fresh World per episode, the recorded targets, the
// recorded number of World::step calls (Bullet's stepSimulation plus the two-line servo law).
void BM_RawBullet(benchmark::State& state) {
  const Trace& t = trace();
  sim::WorldConfig c;
  c.base_pose = t.start_pose;
  long substeps = 0;
  for (auto _ : state) {
    for (const auto& episode : t.episodes) {
      sim::World w(*model(), c, t.start_q);
      for (const auto& [target, n] : episode) {
        w.setServoTargets(target);
        for (int k = 0; k < n; ++k) w.step();
      }
    }
    substeps += t.substeps;
  }
  state.counters["substeps/s"] = benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kIsRate);
}

// The env replaying the same actions: touch queries, step-end checks, observations, rewards.
void BM_CrawlerEnvReplay(benchmark::State& state) {
  const Trace& t = trace();
  env::CrawlerEnv e(model());
  const auto& m = *model();
  long substeps = 0;
  for (auto _ : state) {
    const auto before = e.totalSubsteps();
    for (const auto& episode : t.episodes) {
      e.reset(0);
      for (const auto& [target, n] : episode) {
        Eigen::VectorXd a(2);
        for (int j = 0; j < 2; ++j) {
          const auto& joint = m.joints()[static_cast<std::size_t>(m.actuatedJoints()[static_cast<std::size_t>(j)])];
          a[j] = (target[j] - joint.lower) / (joint.upper - joint.lower);
        }
        benchmark::DoNotOptimize(e.step(a));
      }
    }
    substeps += static_cast<long>(e.totalSubsteps() - before);
  }
  state.counters["substeps/s"] = benchmark::Counter(static_cast<double>(substeps), benchmark::Counter::kIsRate);
}

void BM_CrawlerEnv(benchmark::State& state) {
  env::CrawlerEnv e(model());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd a(2);
  long steps = 0;
  const auto substeps0 = e.totalSubsteps();
  e.reset(0);
  for (auto _ : state) {
    a << u(rng), u(rng);
    benchmark::DoNotOptimize(e.step(a));
    if (++steps % 20 == 0) e.reset(static_cast<std::uint64_t>(steps));
  }
  state.counters["substeps/s"] = benchmark::Counter(static_cast<double>(e.totalSubsteps() - substeps0), benchmark::Counter::kIsRate);
  state.counters["env_steps/s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

// A fresh world per episode: what reset() costs.
void BM_Reset(benchmark::State& state) {
  env::CrawlerEnv e(model());
  for (auto _ : state) benchmark::DoNotOptimize(e.reset(0));
}

BENCHMARK(BM_RawBullet)->MinTime(2.0);
BENCHMARK(BM_CrawlerEnvReplay)->MinTime(2.0);
BENCHMARK(BM_CrawlerEnv)->MinTime(1.0);
BENCHMARK(BM_Reset)->MinTime(0.5);

// Keeps the counters so the ratio is printed from this one run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, std::map<std::string, double>> figures;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      for (const auto& [name, c] : r.counters) figures[r.benchmark_name()][name] = c.value;
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  auto get = [&](const std::string& b, const std::string& c) {
    for (const auto& [name, counters] : reporter.figures)
      if (name.rfind(b, 0) == 0 && counters.count(c)) return counters.at(c);
    return 0.0;
  };
  const double raw = get("BM_RawBullet", "substeps/s"),
               replay = get("BM_CrawlerEnvReplay", "substeps/s"),
               decisions = get("BM_CrawlerEnv", "env_steps/s");
  if (raw > 0 && replay > 0) {
    std::printf("\nsame recorded episodes (%zu x 20 random actions, %ld substeps):\n",
                trace().episodes.size(), trace().substeps);
    std::printf("  raw Bullet (World::step)  %10.0f substeps/s\n", raw);
    std::printf("  CrawlerEnv                %10.0f substeps/s  = %.3f of raw (overhead %.1f%%)\n",
                replay, replay / raw, 100.0 * (raw / replay - 1.0));
    std::printf("  CrawlerEnv random actions %10.0f env steps/s on one core\n", decisions);
  }
  return 0;
}
