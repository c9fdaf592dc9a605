// Wall time of `crawler experiment --preset quick` (8 runs: 4 methods x 2 trials, the reference
// lines and Figure 6) with 1, 2, ... jobs, in one process, and the speedup over 1 job. The runs
// are independent and seeded, so every job count produces the same curves: the benchmark checks
// that too (summary.json and curves.csv byte for byte). Usage: crawler_experiment_bench
// [--benchmark_filter=...] (default jobs 1 and 2).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>

#include <benchmark/benchmark.h>

#include "crawler/experiment/experiment.hpp"

namespace {

namespace fs = std::filesystem;
std::map<int, double> g_wall;                    // jobs -> wall seconds of the experiment
std::map<int, std::vector<double>> g_finals;     // jobs -> final_eval_mean per method
std::map<int, std::string> g_bytes;              // jobs -> summary.json + curves.csv

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void BM_QuickPreset(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const crawler::experiment::ExperimentConfig c = crawler::experiment::loadExperimentConfig(
      std::string(CRAWLER_SOURCE_DIR) + "/assets/experiments/quick.json");
  const fs::path out = fs::temp_directory_path() / ("crawler_experiment_bench_" + std::to_string(jobs));
  for (auto _ : state) {
    fs::remove_all(out);
    const auto r = crawler::experiment::runExperiment(c, out.string(), jobs);
    g_wall[jobs] = r.wall_seconds;
    g_finals[jobs].clear();
    for (const auto& m : r.methods) g_finals[jobs].push_back(m.final_eval_mean);
    g_bytes[jobs] = slurp(out / "summary.json") + slurp(out / "curves.csv");
    state.SetIterationTime(r.wall_seconds);
  }
  fs::remove_all(out);
  state.counters["runs"] = 8;
}

BENCHMARK(BM_QuickPreset)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\nexperiment --preset quick on %u hardware threads\n",
              std::thread::hardware_concurrency());
  std::printf("%5s  %10s  %8s  %s\n", "jobs", "wall [s]", "speedup",
              "same summary.json and curves.csv bytes as 1 job");
  const auto one = g_wall.find(1);
  for (const auto& [jobs, wall] : g_wall) {
    const bool same = g_finals.count(1) && g_finals[jobs] == g_finals[1] &&
                      g_bytes[jobs] == g_bytes[1] && !g_bytes[1].empty();
    std::printf("%5d  %10.2f  %8.2f  %s\n", jobs, wall,
                one != g_wall.end() ? one->second / wall : 0.0, same ? "yes" : "NO");
  }
  return 0;
}
