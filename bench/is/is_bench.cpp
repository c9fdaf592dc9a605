// IS benchmark: the importance-sampling work of one GA-IS generation against pools of
// N = 30, 100, 300, 1000 stored episodes (M = 20 steps, the crawler's S = 3, J = 2).
//   cached: the LikelihoodCache replaces the two parents (O(N*M) each) and values C = 10
//           children by Shelton IS (one new column each, O(N*M)), using the cached matrix.
//   full:   recomputes the whole N x N matrix log Pr(h_i | theta_j) (O(N^2*M)) and its row
//           log-sum-exps, then values the same C children.
// After the Google Benchmark output a table prints both times and their ratio.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "crawler/is/likelihood_cache.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace {

using crawler::core::Episode;
using crawler::is::LikelihoodCache;
using crawler::policy::SigmoidGaussianPolicy;
using crawler::policy::PolicyShape;
using crawler::core::Rng;

const PolicyShape kShape{3, 2};
constexpr int kSteps = 20;     // M
constexpr int kChildren = 10;  // C

Eigen::VectorXd randomTheta(Rng& rng) {
  Eigen::VectorXd t(kShape.parameterCount());
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = crawler::core::standardNormal(rng);
  return t;
}

// Observations uniform in [0,1]^2 x {0,1}; actions from the policy (the env does not matter to
// the likelihood work).
Episode syntheticEpisode(const Eigen::VectorXd& theta, Rng& rng) {
  const SigmoidGaussianPolicy p(kShape, theta);
  Episode e;
  e.observations.resize(3, kSteps);
  e.actions.resize(2, kSteps);
  e.rewards.resize(kSteps);
  for (int t = 0; t < kSteps; ++t) {
    Eigen::VectorXd x(3);
    x << crawler::core::uniform01(rng), crawler::core::uniform01(rng),
        crawler::core::uniform01(rng) < 0.5 ? 0.0 : 1.0;
    e.observations.col(t) = x;
    e.actions.col(t) = p.sample(x, rng);
    e.rewards(t) = crawler::core::uniform01(rng);
  }
  return e;
}

LikelihoodCache makePool(int n, Rng& rng) {
  std::vector<Eigen::VectorXd> thetas;
  std::vector<Episode> eps;
  for (int j = 0; j < n; ++j) {
    thetas.push_back(randomTheta(rng));
    eps.push_back(syntheticEpisode(thetas.back(), rng));
  }
  LikelihoodCache c(kShape);
  c.reset(std::move(thetas), std::move(eps));
  return c;
}

void BM_Cached(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(1);
  LikelihoodCache pool = makePool(n, rng);
  std::vector<Eigen::VectorXd> children;
  for (int c = 0; c < kChildren; ++c) children.push_back(randomTheta(rng));
  // survivors and their episodes prepared outside the timed region
  std::vector<std::pair<Eigen::VectorXd, Episode>> fresh;
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd t = randomTheta(rng);
    fresh.emplace_back(t, syntheticEpisode(t, rng));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    for (int s = 0; s < 2; ++s, ++k) {
      const auto& f = fresh[k % fresh.size()];
      pool.replace(static_cast<int>(k % std::size_t(n)), f.first, f.second);
    }
    double sum = 0.0;
    for (const auto& c : children) sum += pool.shelton(c).value;
    benchmark::DoNotOptimize(sum);
  }
}

void BM_Full(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Rng rng(1);
  LikelihoodCache pool = makePool(n, rng);
  std::vector<Eigen::VectorXd> children;
  for (int c = 0; c < kChildren; ++c) children.push_back(randomTheta(rng));
  for (auto _ : state) {
    const Eigen::MatrixXd m = pool.recomputeMatrix();
    Eigen::VectorXd mix(n);
    for (int i = 0; i < n; ++i) mix(i) = crawler::is::logSumExp(m.row(i).transpose());
    double sum = 0.0;
    for (const auto& c : children)
      sum += crawler::is::sheltonIs(pool.logLikelihoodsUnder(c), mix, pool.returns()).value;
    benchmark::DoNotOptimize(sum);
  }
}

BENCHMARK(BM_Cached)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Full)->Arg(30)->Arg(100)->Arg(300)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Console output as usual, plus the times collected for the table.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      const std::string name = r.benchmark_name();  // e.g. "BM_Cached/300"
      const auto slash = name.find('/');
      const int n = std::stoi(name.substr(slash + 1));
      // GetAdjustedRealTime is in the run's time unit (microseconds here)
      (name.rfind("BM_Cached", 0) == 0 ? cached : full)[n] = r.GetAdjustedRealTime();
    }
  }
  std::map<int, double> cached, full;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf("\nIS work per GA-IS generation: C = %d children, M = %d, S = 3, J = 2\n", kChildren,
              kSteps);
  std::printf("%6s  %14s  %14s  %8s  %16s\n", "N", "cached [ms]", "full [ms]", "ratio",
              "cached/N [us]");
  for (const auto& [n, c] : reporter.cached) {
    const auto f = reporter.full.find(n);
    const double full_ms = f == reporter.full.end() ? 0.0 : f->second / 1000.0;
    std::printf("%6d  %14.3f  %14.3f  %8.1f  %16.3f\n", n, c / 1000.0, full_ms,
                full_ms > 0 ? full_ms / (c / 1000.0) : 0.0, c / n);
  }
  return 0;
}
