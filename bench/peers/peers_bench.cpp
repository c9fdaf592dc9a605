// Peers benchmark: one generation of CMA-ES and xNES for 30 parameters, lambda = 14 and 30, box
// [-5, 5]^30, sigma0 0.1. The values are uniform random numbers, not a function that the search
// would converge on: thousands of generations on the sphere would shrink the steps towards
// subnormal numbers and time those instead. Their cost is negligible here.
//   AskTell: PagmoAskTell::tell (the replayed evolve on copies of the algorithm and population,
//            then the recording evolve that makes the next ask) + ask; the ask/tell cost.
//   Evolve:  one pagmo evolve with gen = 1 and memory on a problem that draws the values
//            itself: what pagmo costs when it drives the evaluations.
// The difference is the overhead of the ask/tell adapter per generation.
#include <random>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "crawler/peers/pagmo_ask_tell.hpp"

namespace {

using crawler::peers::PagmoAskTell;
using crawler::peers::PeerAlgorithm;

constexpr int kDim = 30;
constexpr double kBound = 5.0;
constexpr double kSigma0 = 0.1;
constexpr unsigned kSeed = 1;

std::vector<Eigen::VectorXd> initialVectors(int n) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(-kBound, kBound);
  std::vector<Eigen::VectorXd> xs(static_cast<std::size_t>(n), Eigen::VectorXd(kDim));
  for (auto& x : xs)
    for (Eigen::Index j = 0; j < kDim; ++j) x(j) = u(rng);
  return xs;
}

void askTell(benchmark::State& state, PeerAlgorithm a) {
  const int pop = static_cast<int>(state.range(0));
  crawler::peers::PeerSettings s;
  s.population = pop;
  s.sigma0 = kSigma0;
  s.bound = kBound;
  PagmoAskTell o(a, s, initialVectors(pop), kSeed);
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> values(static_cast<std::size_t>(pop));
  for (auto _ : state) {
    benchmark::DoNotOptimize(o.ask().data());
    for (double& v : values) v = u(rng);
    o.tell(values);
  }
}

struct RandomValues {
  mutable std::mt19937_64 rng{kSeed};
  pagmo::vector_double fitness(const pagmo::vector_double&) const {
    return {std::uniform_real_distribution<double>(0.0, 1.0)(rng)};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(kDim, -kBound), pagmo::vector_double(kDim, kBound)};
  }
};

void evolve(benchmark::State& state, PeerAlgorithm a) {
  const int pop = static_cast<int>(state.range(0));
  pagmo::population p(RandomValues{}, 0u, kSeed);
  for (const auto& x : initialVectors(pop))
    p.push_back(pagmo::vector_double(x.data(), x.data() + kDim));
  // the settings PagmoAskTell uses (see makeAlgorithm in lib/crawler/peers/pagmo_ask_tell.cpp)
  const pagmo::algorithm algo =
      a == PeerAlgorithm::Cmaes
          ? pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, kSigma0, 0, 0, true, true, kSeed)}
          : pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, kSigma0, 0, 0, true, true, kSeed)};
  for (auto _ : state) p = algo.evolve(p);
}

void BM_AskTell_Cmaes(benchmark::State& s) {
  askTell(s, PeerAlgorithm::Cmaes);
}
void BM_Evolve_Cmaes(benchmark::State& s) {
  evolve(s, PeerAlgorithm::Cmaes);
}
void BM_AskTell_Xnes(benchmark::State& s) {
  askTell(s, PeerAlgorithm::Xnes);
}
void BM_Evolve_Xnes(benchmark::State& s) {
  evolve(s, PeerAlgorithm::Xnes);
}

}  // namespace

BENCHMARK(BM_AskTell_Cmaes)->Arg(14)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Evolve_Cmaes)->Arg(14)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AskTell_Xnes)->Arg(14)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Evolve_Xnes)->Arg(14)->Arg(30)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
