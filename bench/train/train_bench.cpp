// Wall time of the README's main training run, `crawler train --urdf robots/crawler.urdf --steps
// 30000` (GA-IS, seed 0, evaluation every 1000 steps), in one process with 1, 2, ... threads
// (learn::EnvPool), from loading the URDF to the last record (the CLI adds its file writes: a
// checkpoint, curve.csv and policy.json per evaluation, about 1 ms each). Prints the median,
// min and max over the repetitions, and whether every thread count gave the same records and
// policy bit for bit. Usage: crawler_train_bench [REPETITIONS=5] [STEPS=30000] [THREADS...=1 2]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "crawler/env/crawler_env.hpp"
#include "crawler/learn/learner.hpp"

namespace {

using namespace crawler;

struct Run {
  double wall = 0.0;
  std::vector<learn::Record> records;
  Eigen::VectorXd best;
};

Run trainOnce(std::uint64_t steps, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  auto model = std::make_shared<const robot::RobotModel>(
      robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  const env::EnvFactory make = [model] { return std::make_unique<env::CrawlerEnv>(model); };
  const std::unique_ptr<env::Env> first = make();
  learn::EnvPool pool(*first, make, threads);
  const policy::PolicyShape shape{first->spaces().observation.size(),
                                  first->spaces().action.size()};
  learn::Learner learner(learn::LearnerConfig("ga-is"), shape, 0);
  learner.run(pool, steps);
  Run r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.records = learner.records();
  r.best = learner.bestParameters();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::uint64_t steps = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 30000;
  std::vector<int> thread_counts;
  for (int i = 3; i < argc; ++i) thread_counts.push_back(std::max(1, std::atoi(argv[i])));
  if (thread_counts.empty()) thread_counts = {1, 2};
  std::map<int, std::vector<double>> walls;
  std::map<int, bool> same;
  Run reference;
  bool have_reference = false;
  // interleaved (1, 2, 1, 2, ...) so that a change in the machine's load hits every count alike
  for (int k = 0; k < reps; ++k)
    for (int threads : thread_counts) {
      Run r = trainOnce(steps, threads);
      walls[threads].push_back(r.wall);
      if (!have_reference) {
        reference = r;
        have_reference = true;
      }
      const bool equal = r.records == reference.records && r.best == reference.best;
      same[threads] = (same.count(threads) ? same[threads] : true) && equal;
    }
  std::printf(
      "crawler train --urdf robots/crawler.urdf --steps %llu (GA-IS, seed 0), %d "
      "repetitions, %u hardware threads\n",
      static_cast<unsigned long long>(steps), reps, std::thread::hardware_concurrency());
  std::printf("%8s  %10s  %8s  %8s  %8s  %s\n", "threads", "median [s]", "min", "max", "speedup",
              "same run as the first");
  double base = 0.0;
  for (auto& [threads, w] : walls) {
    std::sort(w.begin(), w.end());
    const double median =
        w.size() % 2 ? w[w.size() / 2] : 0.5 * (w[w.size() / 2 - 1] + w[w.size() / 2]);
    if (base == 0.0) base = median;
    std::printf("%8d  %10.2f  %8.2f  %8.2f  %8.2f  %s\n", threads, median, w.front(), w.back(),
                base / median, same[threads] ? "yes" : "NO");
  }
  for (const auto& [threads, ok] : same)
    if (!ok) return 1;
  return 0;
}
