// Archive benchmark: the importance-sampling work of one GA-IS generation with an experience
// archive of K episodes (learn::ArchiveValuation: value the two parents and C children over the
// archive, then the two survivors' fresh episodes enter it), against the env work of the same
// generation (its 2 episodes of M = 20 steps in the default crawler), measured in one run.
// Episodes are real crawler episodes of random policies (parameters ~ N(0, 2^2), as the GA's
// initial population), reused cyclically for the larger archives.
//   env:     2 episodes of 20 steps (CrawlerEnv, reset included)
//   archive: valueFamily + 2 replace() with K = 30 ... 3000, C = 10, 30 and 50; and in the
//            class periodic-gaussian-fine with survivors confirm, without and with
//            ess_target 3 (K = 300 and 1000, C = 10 and 50)
//   columns: one child's likelihoods over 1000 episodes, batch kernel against the reference;
//            and on other shapes (M, S, J), time per decision and action dimension
// After the Google Benchmark output a table prints, per K and C, the IS time, its share of the
// generation (IS / (IS + env)) and the IS time per archive episode (flat = linear in K).
// --kernel=generic|avx512 forces a path of the batch kernel (is/batch_likelihood.hpp).
#include <cstdio>
#include <map>
#include <stdexcept>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "crawler/env/crawler_env.hpp"
#include "crawler/is/batch_likelihood.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/policy/periodic_gaussian.hpp"
#include "crawler/robot/robot_model.hpp"

namespace {

using crawler::core::Episode;
using crawler::core::Rng;
constexpr int kSteps = 20;       // M
constexpr int kPopulation = 30;  // N

std::shared_ptr<const crawler::robot::RobotModel> model() {
  static const auto m = std::make_shared<const crawler::robot::RobotModel>(
      crawler::robot::loadUrdfFile(std::string(CRAWLER_SOURCE_DIR) + "/robots/crawler.urdf"));
  return m;
}

// The crawler's shape in the paper's class (fine = false) or in periodic-gaussian-fine.
crawler::policy::PolicyShape shape(bool fine = false) {
  static crawler::env::CrawlerEnv e(model());
  crawler::policy::PolicyShape s{e.spaces().observation.size(), e.spaces().action.size()};
  if (fine) s.policy_class = &crawler::policy::periodicGaussianFineClass();
  return s;
}

Eigen::VectorXd randomTheta(Rng& rng, bool fine = false) {
  Eigen::VectorXd t(shape(fine).parameterCount());
  for (Eigen::Index k = 0; k < t.size(); ++k) t(k) = 2.0 * crawler::core::standardNormal(rng);
  return t;
}

// 240 policies and one real episode of each, reused cyclically for larger archives; in the fine
// class 1000 policies, so that an archive of up to 1000 holds no episode twice (a child whose
// weight sits on one episode then has an ESS of 1, not of the episode's copies, and the
// tempering has work to do).
const std::vector<std::pair<Eigen::VectorXd, Episode>>& experience(bool fine = false) {
  static const auto make = [](bool f) {
    std::vector<std::pair<Eigen::VectorXd, Episode>> out;
    crawler::env::CrawlerEnv e(model());
    Rng rng(11);
    for (int k = 0; k < (f ? 1000 : 240); ++k) {
      Eigen::VectorXd t = randomTheta(rng, f);
      const auto p = shape(f).make(t);
      Episode h = crawler::learn::runEpisode(e, *p, kSteps, rng(), rng);
      out.emplace_back(std::move(t), std::move(h));
    }
    return out;
  };
  static const auto paper = make(false);
  static const auto fine_class = make(true);
  return fine ? fine_class : paper;
}

void BM_EnvGeneration(benchmark::State& state) {
  crawler::env::CrawlerEnv e(model());
  Rng rng(3);
  const auto& ex = experience();
  std::size_t k = 0;
  for (auto _ : state) {
    for (int s = 0; s < 2; ++s, ++k) {
      const auto p = shape().make(ex[k % ex.size()].first);
      benchmark::DoNotOptimize(crawler::learn::runEpisode(e, *p, kSteps, rng(), rng));
    }
  }
}

// An archive of `capacity` episodes, its population the first N policies; returns the index of
// the next experience to add.
std::size_t fillArchive(crawler::learn::ArchiveValuation& v, int capacity, bool fine) {
  const auto& ex = experience(fine);
  std::vector<Eigen::VectorXd> members;
  std::vector<Episode> episodes;
  for (int j = 0; j < kPopulation; ++j) {
    members.push_back(ex[std::size_t(j)].first);
    episodes.push_back(ex[std::size_t(j)].second);
  }
  v.initialise(members, episodes);
  std::size_t k = kPopulation;
  while (v.archive().size() < capacity) {
    Episode h = ex[k % ex.size()].second;
    v.replace(int(k % kPopulation), ex[k % ex.size()].first, {}, &h);
    ++k;
  }
  return k;
}

void archiveGeneration(benchmark::State& state, double ess_target, bool confirm, bool fine) {
  const int capacity = static_cast<int>(state.range(0));
  const int children = static_cast<int>(state.range(1));
  const auto& ex = experience(fine);
  crawler::learn::ArchiveValuation v(shape(fine), capacity, 0.0, ess_target, confirm);
  std::size_t k = fillArchive(v, capacity, fine);  // outside the timed loop
  Rng rng(5);
  std::vector<Eigen::VectorXd> kids;
  for (int c = 0; c < children; ++c) kids.push_back(randomTheta(rng, fine));
  if (ess_target > 0.0) {  // the share of the family's values whose ESS the tempering lifts
    crawler::learn::ArchiveValuation plain(shape(fine), capacity, 0.0);
    fillArchive(plain, capacity, fine);
    int below = 0;
    const auto values = plain.valueFamily({0, 1}, kids, nullptr);
    for (const auto& e : values) below += e.ess < ess_target ? 1 : 0;
    state.counters["tempered_share"] = double(below) / double(values.size());
  }
  for (auto _ : state) {
    const auto values = v.valueFamily({0, 1}, kids, nullptr);
    benchmark::DoNotOptimize(values.data());
    for (int s = 0; s < 2; ++s, ++k) {  // two survivors: children, with fresh episodes
      Episode h = ex[k % ex.size()].second;
      v.replace(s, kids[std::size_t(s)], values[std::size_t(2 + s)], &h);
    }
  }
}

void BM_ArchiveGeneration(benchmark::State& state) {
  archiveGeneration(state, 0.0, false, false);
}

// The variant of robots-temper (README) on the crawler: class periodic-gaussian-fine, the
// confirm rule, and every IS value tempered to an ESS of at least 3 (--survivors confirm
// --ess-target 3: each value whose ESS is below 3 bisects its tempering exponent); last
// argument 0: without the tempering, 1: with it. The counter tempered_share is the share of the
// family's values whose plain ESS is below 3.
void BM_ArchiveFine(benchmark::State& state) {
  archiveGeneration(state, state.range(2) != 0 ? 3.0 : 0.0, true, true);
}

// One child's column over an archive of 1000 episodes: the batch kernel against the reference
// (double precision, Policy::logProbEpisode per episode), and the batch kernel's two layouts.
struct ColumnFixture {
  std::vector<Episode> episodes;
  crawler::is::EpisodeColumnStore store{shape().observation_size, shape().action_size};
  ColumnFixture() {
    const auto& ex = experience();
    for (int i = 0; i < 1000; ++i) {
      episodes.push_back(ex[std::size_t(i) % ex.size()].second);
      store.set(i, episodes.back());
    }
  }
};
const ColumnFixture& columns() {
  static const ColumnFixture f;
  return f;
}

void BM_ColumnReference(benchmark::State& state) {
  Rng rng(9);
  const auto p = shape().make(randomTheta(rng));
  for (auto _ : state)
    for (const Episode& h : columns().episodes) benchmark::DoNotOptimize(p->logProbEpisode(h));
}

void BM_ColumnBatch(benchmark::State& state) {
  Rng rng(9);
  const auto p = shape().make(randomTheta(rng));
  for (auto _ : state) {
    const crawler::is::BatchPolicy bp(*p);  // its tables included, as a child pays them
    benchmark::DoNotOptimize(crawler::is::batchLogLikelihoods(bp, columns().store).data());
  }
}

// One new episode under 1000 policies (an archive row), from the policies packed once, as the
// archive keeps them (is::PolicyRowStore).
void BM_RowBatch(benchmark::State& state) {
  Rng rng(9);
  crawler::is::PolicyRowStore rows(shape().observation_size, shape().action_size);
  for (int j = 0; j < 1000; ++j)
    rows.set(j, crawler::is::BatchPolicy(*shape().make(randomTheta(rng))));
  for (auto _ : state)
    benchmark::DoNotOptimize(crawler::is::batchLogLikelihoods(rows, columns().episodes[0]).data());
}

// The batch kernel's column on other shapes (random episodes of 1000 x M decisions, S
// observations, J action dimensions): time per decision and action dimension shows whether it
// stays linear in M and J. BM_ColumnPeriodic is the same for the periodic class (the last
// S - J observations touch bits, 0 or 1), by the batch kernel (last argument 0) and by the
// double-precision reference the archive used before the kernel took the class (1).
std::vector<Episode> randomEpisodes(int s, int j, int m, int touch_from, Rng& rng) {
  std::vector<Episode> out;
  for (int i = 0; i < 1000; ++i) {
    Episode h;
    h.observations.resize(s, m);
    h.actions.resize(j, m);
    h.rewards = Eigen::VectorXd::Zero(m);
    for (int t = 0; t < m; ++t) {
      for (int k = 0; k < s; ++k) {
        const double u = crawler::core::uniform01(rng);
        h.observations(k, t) = k < touch_from ? u : (u < 0.4 ? 1.0 : 0.0);
      }
      for (int i2 = 0; i2 < j; ++i2) h.actions(i2, t) = crawler::core::uniform01(rng);
    }
    out.push_back(std::move(h));
  }
  return out;
}

void columnShape(benchmark::State& state, const crawler::policy::PolicyShape& sh, int m,
                 int touch_from, bool reference) {
  Rng rng(13);
  const std::vector<Episode> episodes =
      randomEpisodes(sh.observation_size, sh.action_size, m, touch_from, rng);
  crawler::is::EpisodeColumnStore store(sh.observation_size, sh.action_size);
  for (int i = 0; i < 1000; ++i) store.set(i, episodes[std::size_t(i)]);
  Eigen::VectorXd theta(sh.parameterCount());
  for (Eigen::Index k = 0; k < theta.size(); ++k) theta(k) = crawler::core::standardNormal(rng);
  const auto p = sh.make(theta);
  const crawler::is::BatchPolicy bp(*p);
  for (auto _ : state) {
    if (reference) {
      for (const Episode& h : episodes) benchmark::DoNotOptimize(p->logProbEpisode(h));
    } else {
      benchmark::DoNotOptimize(crawler::is::batchLogLikelihoods(bp, store).data());
    }
  }
  state.counters["ns_per_decision_dim"] = benchmark::Counter(
      double(state.iterations()) * 1000.0 * m * sh.action_size,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ColumnShape(benchmark::State& state) {
  const int s = int(state.range(0)), j = int(state.range(1)), m = int(state.range(2));
  columnShape(state, crawler::policy::PolicyShape{s, j}, m, s, false);
}

void BM_ColumnPeriodic(benchmark::State& state) {
  const int s = int(state.range(0)), j = int(state.range(1)), m = int(state.range(2));
  columnShape(state, {s, j, &crawler::policy::periodicGaussianClass()}, m, j, state.range(3) != 0);
}

BENCHMARK(BM_ColumnShape)
    ->Args({3, 2, 20})    // the crawler
    ->Args({3, 2, 80})    // four times the episode
    ->Args({16, 12, 20})  // quadruped12's shape
    ->Args({18, 12, 20})  // hexapod's
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ColumnPeriodic)
    ->ArgsProduct({{12}, {8}, {20}, {0, 1}})   // quadruped8's shape: kernel, reference
    ->ArgsProduct({{16}, {12}, {20}, {0, 1}})  // quadruped12's
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ColumnReference)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ColumnBatch)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RowBatch)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EnvGeneration)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ArchiveGeneration)
    ->ArgsProduct({{30, 100, 300, 1000, 3000}, {10, 30, 50}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ArchiveFine)
    ->ArgsProduct({{300, 1000}, {10, 50}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      const std::string name = r.benchmark_name();  // "BM_ArchiveGeneration/300/10"
      if (name.rfind("BM_ColumnShape", 0) == 0) continue;  // its counter is in the output
      if (name.rfind("BM_ColumnPeriodic", 0) == 0) {  // "BM_ColumnPeriodic/12/8/20/1"
        periodic_us[name] = r.GetAdjustedRealTime();
        continue;
      }
      if (name.rfind("BM_Column", 0) == 0 || name.rfind("BM_Row", 0) == 0) {
        kernel_us[name] = r.GetAdjustedRealTime();
        continue;
      }
      if (name.rfind("BM_EnvGeneration", 0) == 0) {
        env_us = r.GetAdjustedRealTime();
        continue;
      }
      const auto a = name.find('/'), b = name.find('/', a + 1);
      if (name.rfind("BM_ArchiveFine", 0) == 0) {  // "BM_ArchiveFine/1000/50/1"
        const auto c = name.find('/', b + 1);
        fine_us[{std::stoi(name.substr(a + 1, b - a - 1)), std::stoi(name.substr(b + 1, c - b - 1)),
                 std::stoi(name.substr(c + 1))}] = r.GetAdjustedRealTime();
        continue;
      }
      is_us[{std::stoi(name.substr(a + 1, b - a - 1)), std::stoi(name.substr(b + 1))}] =
          r.GetAdjustedRealTime();
    }
  }
  double env_us = 0.0;
  std::map<std::pair<int, int>, double> is_us;
  std::map<std::tuple<int, int, int>, double> fine_us;  // K, C, tempered
  std::map<std::string, double> kernel_us;
  std::map<std::string, double> periodic_us;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  // --kernel=generic|avx512 forces a path of the batch kernel (default: the fastest the
  // CPU has); the rest is Google Benchmark's
  std::vector<char*> args;
  std::string path;
  for (int a = 0; a < argc; ++a) {
    const std::string s = argv[a];
    if (s.rfind("--kernel=", 0) == 0)
      path = s.substr(9);
    else
      args.push_back(argv[a]);
  }
  argc = int(args.size());
  argv = args.data();
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    using crawler::is::KernelPath;
    if (path == "generic") crawler::is::setKernelPath(KernelPath::generic);
    else if (path == "avx512") crawler::is::setKernelPath(KernelPath::avx512);
    else if (!path.empty()) throw std::invalid_argument("--kernel: generic or avx512, not " + path);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crawler_is_archive_bench: %s\n", e.what());
    return 2;
  }
  experience();  // the episodes, before any timing
  experience(true);
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  std::printf(
      "\nOne GA-IS generation with an archive of K episodes: N = %d, M = %d; env = its 2 "
      "episodes in the default crawler: %.3f ms\n",
      kPopulation, kSteps, reporter.env_us / 1000.0);
  const auto k = [&](const char* n) { return reporter.kernel_us.count(n) ? reporter.kernel_us[n] : 0.0; };
  if (k("BM_ColumnBatch") > 0)
    std::printf(
        "Batch kernel (%s): one child's column over 1000 episodes %.1f us against the reference's "
        "%.1f us (%.1fx); one episode under 1000 policies %.1f us\n",
        crawler::is::kernelPathName(), k("BM_ColumnBatch"), k("BM_ColumnReference"),
        k("BM_ColumnReference") / k("BM_ColumnBatch"), k("BM_RowBatch"));
  for (const char* shape : {"12/8/20", "16/12/20"}) {
    const std::string base = std::string("BM_ColumnPeriodic/") + shape;
    const auto b = reporter.periodic_us.find(base + "/0"), r = reporter.periodic_us.find(base + "/1");
    if (b != reporter.periodic_us.end() && r != reporter.periodic_us.end())
      std::printf("Periodic class, S/J/M = %s: one column over 1000 episodes %.1f us against the "
                  "reference's %.1f us (%.1fx)\n",
                  shape, b->second, r->second, r->second / b->second);
  }
  std::printf("%6s  %4s  %10s  %22s  %18s\n", "K", "C", "IS [ms]", "IS share of generation",
              "IS / K [us]");
  for (const auto& [kc, us] : reporter.is_us)
    std::printf("%6d  %4d  %10.3f  %21.1f%%  %18.3f\n", kc.first, kc.second, us / 1000.0,
                reporter.env_us > 0 ? 100.0 * us / (us + reporter.env_us) : 0.0, us / kc.first);
  if (!reporter.fine_us.empty())
    std::printf("Class periodic-gaussian-fine, survivors confirm (BM_ArchiveFine), without and "
                "with ess_target 3:\n%6s  %4s  %10s  %10s  %14s  %14s\n", "K", "C", "IS [ms]",
                "tempered", "share", "tempered share");
  for (const auto& [kct, us] : reporter.fine_us) {
    if (std::get<2>(kct) != 0) continue;
    const auto t = reporter.fine_us.find({std::get<0>(kct), std::get<1>(kct), 1});
    const double tus = t == reporter.fine_us.end() ? 0.0 : t->second;
    const auto share = [&](double x) { return reporter.env_us > 0 ? 100.0 * x / (x + reporter.env_us) : 0.0; };
    std::printf("%6d  %4d  %10.3f  %10.3f  %13.1f%%  %13.1f%%\n", std::get<0>(kct), std::get<1>(kct),
                us / 1000.0, tus / 1000.0, share(us), share(tus));
  }
  return 0;
}
