// Stateless random draws on a std::mt19937_64: every function reads raw engine output and keeps
// nothing between calls, so the engine's state is the whole random state (checkpointable with
// operator<<) and results are identical across standard libraries. std::normal_distribution is
// avoided on purpose: it caches its second Box-Muller value.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace crawler::core {

using Rng = std::mt19937_64;

// Uniform on [0, 1) with 53 random bits.
inline double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform on (0, 1]: safe to take the log of.
inline double uniformOpen01(Rng& rng) {
  return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;
}

// Standard normal by Box-Muller from two fresh engine outputs (the sine twin is discarded).
inline double standardNormal(Rng& rng) {
  const double u1 = uniformOpen01(rng);
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925 * u2);
}

// Uniform integer in [0, n), n >= 1, without modulo bias (rejection of the top remainder).
inline std::uint64_t uniformIndex(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % n;
}

// SplitMix64 finaliser: derives well-mixed independent seeds from one user seed.
inline std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The named random streams: Rng(mixSeed(user_seed, stream)). Each consumer of randomness has
// its own stream, so adding draws to one never shifts another's. The values are fixed forever:
// changing one changes every result that depends on it. (Experiment trial k of a method uses the
// learner seed mixSeed(experiment seed, k), a derivation rather than a stream.)
namespace stream {
constexpr std::uint64_t kLearner = 0;              // a learner's own draws: initial population,
                                                   // parents, crossover, episode seeds (reset,
                                                   // actions: learn/rollout.hpp)
constexpr std::uint64_t kEvaluation = 1;           // a learner's evaluation episodes
constexpr std::uint64_t kGaitNoise = 4;            // `crawler gait --noise`: noisy episodes
constexpr std::uint64_t kSearchCandidates = 5;     // policy search: candidate parameters
constexpr std::uint64_t kSearchEpisodes = 2;       // policy search: its valuation episodes
constexpr std::uint64_t kSearchCheck = 3;          // `crawler search`: the re-valuation episodes
constexpr std::uint64_t kRender = 7;               // `crawler render`: reset seed, sampled actions
constexpr std::uint64_t kEvalCommand = 0xE7A1;     // `crawler eval`: reset seeds, action noise
constexpr std::uint64_t kRandomReference = 7001;   // experiment: the random-policy reference
constexpr std::uint64_t kFigure6 = 7002;           // experiment: Figure 6's real episodes
constexpr std::uint64_t kCeilingReference = 7003;  // experiment: the class ceiling's reference
// Every stream above, each once: their ids are distinct (tests/core/random_test.cpp), so no two
// uses of one seed draw the same numbers. (Until issue 22, kGaitNoise was kLearner's 0 and
// kSearchCandidates kEvaluation's 1; the learners' streams kept their ids, so every committed
// learning result is unchanged; gait noise and searches drew new numbers.)
inline constexpr std::uint64_t kAll[] = {
    kLearner, kEvaluation,  kGaitNoise,       kSearchCandidates, kSearchEpisodes,  kSearchCheck,
    kRender,  kEvalCommand, kRandomReference, kFigure6,          kCeilingReference};
}  // namespace stream

}  // namespace crawler::core
