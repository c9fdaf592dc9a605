// EnvPool: Envs of one kind for running independent episodes at once, one Env per worker. The
// learner driver runs a generation's episodes and its evaluation episodes through a pool; the
// results never depend on the number of threads, because every episode's random seeds are
// drawn before the parallel region (learn/rollout.hpp) and its result is written back in
// request order.
//
// Threads: a serial pool runs every job on the one Env it was given. A pool of N >= 2 threads
// owns a TBB arena of N threads. A pool of 0 threads ("shared") runs in the TBB arena of its
// caller: a learner inside an experiment's parallel loop over runs shares that loop's workers,
// so one long generation (naive-GA-2's first) spreads over every core. Jobs of one forEach are
// isolated: a thread waiting for them takes no unrelated task (another run) meanwhile. Envs
// beyond the first are made by the factory when a worker first needs one, and kept.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "crawler/env/env.hpp"

namespace crawler::learn {

class EnvPool {
 public:
  static constexpr int kShared = 0;  // threads: the caller's TBB arena

  // Serial: every job runs on `env`.
  explicit EnvPool(env::Env& env);
  // Up to `threads` jobs at once (kShared: the enclosing arena's concurrency), on `env` and on
  // Envs made by `make` (which must make Envs of the same kind: same spaces, same dynamics).
  // threads 1 or an empty factory: serial. Throws std::invalid_argument for threads < 0.
  EnvPool(env::Env& env, env::EnvFactory make, int threads);
  ~EnvPool();
  EnvPool(const EnvPool&) = delete;
  EnvPool& operator=(const EnvPool&) = delete;

  // The Env the pool was made with (its spaces are every Env's; jobs may be running in it).
  env::Env& first() { return first_; }
  bool parallel() const { return parallel_; }
  // Threads of a parallel pool (0: the caller's arena), 1 for a serial one.
  int threads() const { return threads_; }

  // Calls job(env, i) for every i in [0, n), each on an Env no other job uses meanwhile, in any
  // order (serial pools: in order). Returns when every job is done; an exception thrown by a
  // job is rethrown here.
  void forEach(std::size_t n, const std::function<void(env::Env&, std::size_t)>& job);
  // The same one at a time, in order, in the calling thread (on one Env).
  void forEachInOrder(std::size_t n, const std::function<void(env::Env&, std::size_t)>& job);

  // Jobs running in the background, on this pool's threads, while the caller does other work
  // (a learner's evaluation episodes beside its next generations). A serial pool and a shared
  // one run them at once, in start() (as forEach). Destroying a Batch waits for its jobs (and
  // drops their exceptions).
  class Batch {
   public:
    ~Batch();
    Batch(const Batch&) = delete;
    Batch& operator=(const Batch&) = delete;
    // Every job has ended, or one threw (wait() then ends at once, rethrowing it).
    bool done() const;
    // Until every job has ended; rethrows the first exception a job threw (a serial or shared
    // pool's batch, whose jobs ran in start(), keeps it for here).
    void wait();

   private:
    friend class EnvPool;
    Batch() = default;
    struct Impl;
    std::unique_ptr<Impl> impl_;
  };
  // Starts job(env, i) for every i in [0, n), each on an Env no other job uses meanwhile.
  std::unique_ptr<Batch> start(std::size_t n, std::function<void(env::Env&, std::size_t)> job);

 private:
  env::Env* acquire();
  void release(env::Env* e);

  env::Env& first_;
  env::EnvFactory make_;
  int threads_ = 1;
  bool parallel_ = false;
  std::mutex mutex_;
  std::vector<std::unique_ptr<env::Env>> made_;
  std::vector<env::Env*> free_;
  struct Arena;
  std::unique_ptr<Arena> arena_;
};

}  // namespace crawler::learn
