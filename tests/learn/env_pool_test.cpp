// learn/env_pool: every job once, each on an Env no other job uses meanwhile (every Env carries
// an in-use flag that a second job would find set), serial pools in order, exceptions rethrown,
// Envs made lazily and kept, the background Batch, and the shared pool in its caller's arena.
#include "crawler/learn/env_pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "crawler/learn/learner.hpp"

namespace crawler::learn {
namespace {

using namespace std::chrono_literals;

// A trivial Env that knows whether a job is using it.
class FlagEnv : public env::Env {
 public:
  FlagEnv() {
    spaces_.observation = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
    spaces_.action = spaces_.observation;
  }
  const env::Spaces& spaces() const override { return spaces_; }
  Eigen::VectorXd reset(std::uint64_t) override { return Eigen::VectorXd::Zero(1); }
  env::StepResult step(const Eigen::VectorXd& a) override {
    ++steps_;
    return {a, 0.0, 0.0, 1, env::StepEnd::Reached};
  }
  std::uint64_t totalSteps() const override { return steps_; }
  std::uint64_t totalSubsteps() const override { return steps_; }
  std::string describe() const override { return "flag env"; }

  std::atomic<bool> in_use{false};

 private:
  env::Spaces spaces_;
  std::uint64_t steps_ = 0;
};

// What the jobs of a test saw: calls per index, the order, the Envs, overlaps, concurrency.
struct Log {
  explicit Log(std::size_t n) : calls(n) {
    for (auto& c : calls) c = 0;
  }
  std::vector<std::atomic<int>> calls;
  std::atomic<int> overlaps{0}, running{0}, max_running{0};
  std::mutex mutex;
  std::vector<std::size_t> order;
  std::set<const env::Env*> envs;

  // The body of a job: marks its Env in use for `hold`, counts everything.
  void job(env::Env& e, std::size_t i, std::chrono::microseconds hold = 200us) {
    auto& f = dynamic_cast<FlagEnv&>(e);
    if (f.in_use.exchange(true)) ++overlaps;
    const int now = ++running;
    int seen = max_running.load();
    while (now > seen && !max_running.compare_exchange_weak(seen, now)) {
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      order.push_back(i);
      envs.insert(&e);
    }
    ++calls[i];
    e.step(Eigen::VectorXd::Zero(1));
    if (hold.count() > 0) std::this_thread::sleep_for(hold);
    --running;
    f.in_use = false;
  }
  bool everyIndexOnce() const {
    return std::all_of(calls.begin(), calls.end(), [](const std::atomic<int>& c) { return c == 1; });
  }
};

// A factory that counts its calls.
struct Factory {
  std::shared_ptr<std::atomic<int>> made = std::make_shared<std::atomic<int>>(0);
  env::EnvFactory make() const {
    auto m = made;
    return [m] {
      ++*m;
      return std::make_unique<FlagEnv>();
    };
  }
  int count() const { return made->load(); }
};

bool hardwareParallel() {
  return std::thread::hardware_concurrency() >= 2;
}

TEST(EnvPool, SerialPoolRunsEveryJobInOrderOnItsOneEnv) {
  FlagEnv env;
  EnvPool pool(env);
  EXPECT_FALSE(pool.parallel());
  EXPECT_EQ(pool.threads(), 1);
  EXPECT_EQ(&pool.first(), &env);
  Log log(50);
  const auto caller = std::this_thread::get_id();
  bool same_thread = true;
  pool.forEach(50, [&](env::Env& e, std::size_t i) {
    same_thread = same_thread && std::this_thread::get_id() == caller;
    log.job(e, i, 0us);
  });
  EXPECT_TRUE(log.everyIndexOnce());
  std::vector<std::size_t> expected(50);
  for (std::size_t i = 0; i < 50; ++i) expected[i] = i;
  EXPECT_EQ(log.order, expected);
  EXPECT_EQ(log.envs, (std::set<const env::Env*>{&env}));
  EXPECT_TRUE(same_thread);
  EXPECT_EQ(env.totalSteps(), 50u);
  pool.forEach(0, [&](env::Env&, std::size_t) { ADD_FAILURE() << "a job of none"; });
}

TEST(EnvPool, OneThreadOrNoFactoryIsSerialAndMakesNoEnv) {
  for (int threads : {1, 2, EnvPool::kShared}) {
    const bool with_factory = threads == 1;
    FlagEnv env;
    Factory f;
    EnvPool pool(env, with_factory ? f.make() : env::EnvFactory(), threads);
    EXPECT_FALSE(pool.parallel()) << threads;
    EXPECT_EQ(pool.threads(), 1) << threads;
    Log log(30);
    pool.forEach(30, [&](env::Env& e, std::size_t i) { log.job(e, i, 0us); });
    EXPECT_TRUE(log.everyIndexOnce());
    EXPECT_TRUE(std::is_sorted(log.order.begin(), log.order.end())) << threads;
    EXPECT_EQ(log.envs.size(), 1u);
    EXPECT_EQ(f.count(), 0);
  }
}

TEST(EnvPool, RefusesNegativeThreads) {
  FlagEnv env;
  Factory f;
  EXPECT_THROW(EnvPool(env, f.make(), -1), std::invalid_argument);
  EXPECT_THROW(EnvPool(env, {}, -2), std::invalid_argument);
  EnvPool shared(env, f.make(), EnvPool::kShared);
  EXPECT_TRUE(shared.parallel());
  EXPECT_EQ(shared.threads(), 0);
  EnvPool three(env, f.make(), 3);
  EXPECT_TRUE(three.parallel());
  EXPECT_EQ(three.threads(), 3);
  EXPECT_EQ(f.count(), 0) << "no Env is made before a job needs one";
}

// Job 0 of a forEach waits (up to 20 s, for a loaded machine) until a second job runs beside
// it: the pool must run two at once, on two Envs.
bool waitForASecondJob(const Log& log) {
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (log.running.load() < 2) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(EnvPool, ParallelForEachRunsEveryIndexOnceOnAnEnvNoOtherJobUses) {
  for (int threads : {2, 4}) {
    FlagEnv env;
    Factory f;
    EnvPool pool(env, f.make(), threads);
    Log log(200);
    std::atomic<bool> together{true};
    pool.forEach(200, [&](env::Env& e, std::size_t i) {
      log.job(e, i);
      if (i == 0 && hardwareParallel()) {
        auto& fe = dynamic_cast<FlagEnv&>(e);
        fe.in_use = true;  // still this job's
        ++log.running;
        together = waitForASecondJob(log);
        --log.running;
        fe.in_use = false;
      }
    });
    EXPECT_TRUE(log.everyIndexOnce()) << threads;
    EXPECT_EQ(log.overlaps.load(), 0) << threads << " threads: two jobs shared an Env";
    EXPECT_LE(log.max_running.load(), threads);
    EXPECT_TRUE(together.load()) << threads << " threads: no second job ran beside the first";
    EXPECT_LE(f.count(), threads - 1) << "at most one Env per worker beyond the first";
    EXPECT_EQ(int(log.envs.size()), 1 + f.count()) << "every Env made was used";
    EXPECT_TRUE(log.envs.count(&env)) << "the pool's own Env is one of them";
    if (hardwareParallel()) {
      EXPECT_GE(f.count(), 1);
    }
    // the steps of every job went to the Envs that ran them
    std::uint64_t steps = 0;
    for (const env::Env* e : log.envs) steps += e->totalSteps();
    EXPECT_EQ(steps, 200u);
  }
}

TEST(EnvPool, EnvsAreMadeLazilyAndKept) {
  FlagEnv env;
  Factory f;
  EnvPool pool(env, f.make(), 2);
  EXPECT_EQ(f.count(), 0);
  Log one(1);
  pool.forEach(1, [&](env::Env& e, std::size_t i) { one.job(e, i); });
  EXPECT_EQ(f.count(), 0) << "one job runs on the first Env";
  EXPECT_EQ(one.envs, (std::set<const env::Env*>{&env}));
  // six rounds, each with two jobs at once (when the hardware has two threads): a pool that made
  // its second Env afresh every round would call the factory six times
  std::set<const env::Env*> all;
  for (int round = 0; round < 6; ++round) {
    Log log(40);
    std::atomic<bool> together{true};
    pool.forEach(40, [&](env::Env& e, std::size_t i) {
      auto& fe = dynamic_cast<FlagEnv&>(e);
      if (fe.in_use.exchange(true)) ++log.overlaps;
      ++log.running;
      if (i == 0 && hardwareParallel()) together = waitForASecondJob(log);
      --log.running;
      fe.in_use = false;
      log.job(e, i, 50us);
    });
    EXPECT_TRUE(log.everyIndexOnce());
    EXPECT_EQ(log.overlaps.load(), 0);
    EXPECT_TRUE(together.load()) << "round " << round;
    all.insert(log.envs.begin(), log.envs.end());
  }
  EXPECT_LE(f.count(), 1);
  EXPECT_EQ(int(all.size()), 1 + f.count());
  if (hardwareParallel()) {
    EXPECT_EQ(f.count(), 1);
  }
}

TEST(EnvPool, ForEachInOrderRunsInTheCallingThreadOnOneEnv) {
  FlagEnv env;
  Factory f;
  EnvPool pool(env, f.make(), 4);
  Log log(25);
  const auto caller = std::this_thread::get_id();
  bool same_thread = true;
  pool.forEachInOrder(25, [&](env::Env& e, std::size_t i) {
    same_thread = same_thread && std::this_thread::get_id() == caller;
    log.job(e, i, 0us);
  });
  EXPECT_TRUE(same_thread);
  EXPECT_TRUE(std::is_sorted(log.order.begin(), log.order.end()));
  EXPECT_TRUE(log.everyIndexOnce());
  EXPECT_EQ(log.envs.size(), 1u);
  EXPECT_EQ(f.count(), 0);
}

TEST(EnvPool, AJobsExceptionIsRethrownAndThePoolStaysWhole) {
  for (int threads : {1, 2, 4}) {
    FlagEnv env;
    Factory f;
    EnvPool pool(env, f.make(), threads);
    try {
      pool.forEach(30, [&](env::Env& e, std::size_t i) {
        auto& fe = dynamic_cast<FlagEnv&>(e);
        fe.in_use = true;
        std::this_thread::sleep_for(100us);
        fe.in_use = false;
        if (i == 7) throw std::out_of_range("job 7 failed");
      });
      ADD_FAILURE() << threads << ": no exception";
    } catch (const std::out_of_range& e) {
      EXPECT_STREQ(e.what(), "job 7 failed") << threads;
    }
    const int made = f.count();
    // the Env of the failed job went back to the pool: the next rounds need no new one
    for (int round = 0; round < 3; ++round) {
      Log log(40);
      pool.forEach(40, [&](env::Env& e, std::size_t i) { log.job(e, i); });
      EXPECT_TRUE(log.everyIndexOnce()) << threads;
      EXPECT_EQ(log.overlaps.load(), 0) << threads;
    }
    EXPECT_LE(f.count(), std::max(threads - 1, 0)) << threads << " (" << made << " before)";
    // the same through forEachInOrder
    EXPECT_THROW(pool.forEachInOrder(3,
                                     [](env::Env&, std::size_t i) {
                                       if (i == 1) throw std::logic_error("in order");
                                     }),
                 std::logic_error);
    Log after(5);
    pool.forEach(5, [&](env::Env& e, std::size_t i) { after.job(e, i); });
    EXPECT_TRUE(after.everyIndexOnce());
    EXPECT_LE(f.count(), std::max(threads - 1, 0)) << threads;
  }
}

// The Envs of failed jobs go back to the pool: two jobs at once (when the hardware has two
// threads) that both throw, then two at once again, need no Env beyond the first two.
TEST(EnvPool, TheEnvsOfFailedJobsGoBackToThePool) {
  if (!hardwareParallel()) GTEST_SKIP() << "needs two hardware threads";
  FlagEnv env;
  Factory f;
  EnvPool pool(env, f.make(), 2);
  auto both = [&](bool fail) {
    Log log(2);
    std::atomic<int> together{0};
    auto job = [&](env::Env& e, std::size_t i) {
      auto& fe = dynamic_cast<FlagEnv&>(e);
      if (fe.in_use.exchange(true)) ++log.overlaps;
      ++log.running;
      if (waitForASecondJob(log)) ++together;
      ++log.calls[i];
      fe.in_use = false;
      if (fail) throw std::runtime_error("job " + std::to_string(i));
    };
    if (fail)
      EXPECT_THROW(pool.forEach(2, job), std::runtime_error);
    else
      pool.forEach(2, job);
    EXPECT_EQ(together.load(), 2) << "the two jobs did not run at once";
    EXPECT_EQ(log.overlaps.load(), 0);
  };
  both(true);
  EXPECT_EQ(f.count(), 1);
  both(false);
  EXPECT_EQ(f.count(), 1) << "a failed job's Env was lost";
  // the same after a failed forEachInOrder (one Env of the pool)
  EXPECT_THROW(pool.forEachInOrder(1, [](env::Env&, std::size_t) { throw std::logic_error("x"); }),
               std::logic_error);
  both(false);
  EXPECT_EQ(f.count(), 1) << "forEachInOrder lost its Env";
}

TEST(EnvPool, AFactoryThatMakesNoEnvIsAnError) {
  FlagEnv env;
  std::atomic<bool> asked{false};
  EnvPool pool(
      env,
      [&] {
        asked = true;
        return std::unique_ptr<env::Env>();
      },
      2);
  // the first Env serves while it is free: job 0 holds it until a second Env has been asked for
  try {
    pool.forEach(2, [&](env::Env&, std::size_t) {
      const auto until = std::chrono::steady_clock::now() + 20s;
      while (!asked && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    });
    // on one hardware thread the two jobs may run one after the other on the first Env
    EXPECT_FALSE(hardwareParallel()) << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "EnvPool: the env factory returned no env");
  }
}

// A gate the test opens: a job waits at it (up to 20 s, for a loaded machine).
struct Gate {
  std::atomic<bool> open{false};
  void pass() const {
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (!open && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(100us);
  }
};

TEST(EnvPool, BatchRunsInTheBackgroundUntilWaitedFor) {
  FlagEnv env;
  Factory f;
  EnvPool pool(env, f.make(), 2);
  Gate gate;
  Log log(8);
  auto batch = pool.start(8, [&](env::Env& e, std::size_t i) {
    gate.pass();
    log.job(e, i);
  });
  // start() has returned while every job waits at the gate
  EXPECT_FALSE(batch->done());
  EXPECT_EQ(std::count_if(log.calls.begin(), log.calls.end(),
                          [](const std::atomic<int>& c) { return c > 0; }),
            0);
  // the caller may use the pool meanwhile: on Envs the batch does not hold
  Log beside(20);
  pool.forEach(20, [&](env::Env& e, std::size_t i) { beside.job(e, i, 0us); });
  EXPECT_TRUE(beside.everyIndexOnce());
  EXPECT_EQ(beside.overlaps.load(), 0);
  gate.open = true;
  batch->wait();
  EXPECT_TRUE(batch->done());
  EXPECT_TRUE(log.everyIndexOnce());
  EXPECT_EQ(log.overlaps.load(), 0);
  EXPECT_NO_THROW(batch->wait());  // a second wait returns at once
  EXPECT_LE(f.count(), 2) << "one Env per thread of the batch and one for the caller";
  // done() turns true without wait()
  Log log2(6);
  auto b2 = pool.start(6, [&](env::Env& e, std::size_t i) { log2.job(e, i); });
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (!b2->done() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(1ms);
  if (hardwareParallel()) {
    EXPECT_TRUE(b2->done()) << "the pool's worker ran no job in 20 s";
    EXPECT_TRUE(log2.everyIndexOnce());
  }
  b2->wait();
  EXPECT_TRUE(log2.everyIndexOnce());
}

TEST(EnvPool, BatchWaitRethrowsAJobsException) {
  FlagEnv env;
  Factory f;
  EnvPool pool(env, f.make(), 2);
  std::atomic<int> ran{0};
  auto batch = pool.start(10, [&](env::Env&, std::size_t i) {
    ++ran;
    if (i == 3) throw std::runtime_error("batch job 3");
  });
  try {
    batch->wait();
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "batch job 3");
  }
  EXPECT_GE(ran.load(), 1);
  std::printf("  %d of 10 jobs ran\n", ran.load());
  // dropping a failed batch without waiting neither throws nor hangs; the pool stays usable
  {
    auto dropped = pool.start(4, [](env::Env&, std::size_t) { throw std::runtime_error("x"); });
  }
  Log log(30);
  pool.forEach(30, [&](env::Env& e, std::size_t i) { log.job(e, i); });
  EXPECT_TRUE(log.everyIndexOnce());
  EXPECT_EQ(log.overlaps.load(), 0);
  EXPECT_LE(f.count(), 1);
}

TEST(EnvPool, SerialBatchRunsInStartInOrder) {
  FlagEnv env;
  EnvPool pool(env);
  Log log(12);
  auto batch = pool.start(12, [&](env::Env& e, std::size_t i) { log.job(e, i, 0us); });
  EXPECT_TRUE(batch->done());
  EXPECT_TRUE(log.everyIndexOnce());
  EXPECT_TRUE(std::is_sorted(log.order.begin(), log.order.end()));
  EXPECT_NO_THROW(batch->wait());
}

// The shared pool uses the workers of the arena it is called in, no more; a thread waiting for
// its jobs takes no other task of that arena (here: another run of an outer loop) meanwhile.
TEST(EnvPool, SharedPoolRunsInTheCallersArenaIsolated) {
  constexpr int kOuter = 2;
  tbb::task_arena outer(kOuter);
  FlagEnv env;
  Factory f;
  Log log(100);
  outer.execute([&] {
    EnvPool pool(env, f.make(), EnvPool::kShared);
    pool.forEach(100, [&](env::Env& e, std::size_t i) { log.job(e, i); });
  });
  EXPECT_TRUE(log.everyIndexOnce());
  EXPECT_EQ(log.overlaps.load(), 0);
  EXPECT_LE(log.max_running.load(), kOuter);
  EXPECT_LE(f.count(), kOuter - 1);

  // runs of an outer parallel loop, each with a shared pool of its own
  constexpr int kRuns = 6;
  static thread_local int waiting_in = -1;  // the run whose forEach this thread is inside
  std::atomic<int> nested_runs{0}, foreign_jobs{0};
  std::vector<std::unique_ptr<Log>> logs;
  for (int r = 0; r < kRuns; ++r) logs.push_back(std::make_unique<Log>(30));
  outer.execute([&] {
    tbb::parallel_for(0, kRuns, [&](int r) {
      if (waiting_in != -1) ++nested_runs;  // a run started inside another run's forEach
      FlagEnv run_env;
      EnvPool pool(run_env, f.make(), EnvPool::kShared);
      const int saved = waiting_in;
      waiting_in = r;
      // jobs on other threads than the caller's take long: the caller finishes its own and,
      // unless the jobs are isolated, takes another run's task while it waits for theirs
      const auto caller = std::this_thread::get_id();
      pool.forEach(30, [&](env::Env& e, std::size_t i) {
        if (waiting_in != -1 && waiting_in != r) ++foreign_jobs;
        logs[std::size_t(r)]->job(e, i, std::this_thread::get_id() == caller ? 50us : 5000us);
      });
      waiting_in = saved;
    });
  });
  EXPECT_EQ(nested_runs.load(), 0) << "a thread waiting for a run's episodes started another run";
  EXPECT_EQ(foreign_jobs.load(), 0) << "a thread waiting for a run's episodes ran another's";
  for (const auto& l : logs) {
    EXPECT_TRUE(l->everyIndexOnce());
    EXPECT_EQ(l->overlaps.load(), 0);
  }
}

// A task of the caller's arena that appears while the caller waits for a job on another thread
// (here: enqueued by that job) is not taken by the caller inside forEach: the jobs are isolated.
TEST(EnvPool, SharedPoolCallerTakesNoOtherTaskWhileWaiting) {
  tbb::task_arena outer(2);
  static thread_local bool in_for_each = false;
  std::atomic<bool> enqueued{false}, other_done{false}, other_nested{false}, on_other{false};
  FlagEnv env;
  Factory f;
  Log log(20);
  outer.execute([&] {
    EnvPool pool(env, f.make(), EnvPool::kShared);
    const auto caller = std::this_thread::get_id();
    in_for_each = true;
    pool.forEach(20, [&](env::Env& e, std::size_t i) {
      log.job(e, i, 50us);
      if (std::this_thread::get_id() != caller && !enqueued.exchange(true)) {
        on_other = true;
        outer.enqueue([&] {
          if (in_for_each) other_nested = true;
          other_done = true;
        });
        std::this_thread::sleep_for(50ms);  // the caller, done with the rest, waits meanwhile
      }
    });
    in_for_each = false;
  });
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (enqueued && !other_done && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(1ms);
  EXPECT_TRUE(log.everyIndexOnce());
  EXPECT_EQ(log.overlaps.load(), 0);
  if (enqueued) {
    EXPECT_TRUE(other_done.load());
  }
  EXPECT_FALSE(other_nested.load()) << "the caller ran an unrelated task inside forEach";
  if (!on_other) std::printf("  (no job ran on a second thread: isolation not exercised)\n");
}

}  // namespace
}  // namespace crawler::learn

// A job's exception in every kind of Batch, and through the learner.
namespace crawler::learn {
namespace {

// A job's exception in a batch of a serial or shared pool (which runs its jobs in start())
// reaches the caller, from start() or from wait(). (It once crashed: the Batch, destroyed
// unwaited while start() unwound, reached the null arena of a serial or shared pool.)
TEST(EnvPool, SerialAndSharedBatchesPassAJobsExceptionOn) {
  for (int threads : {1, EnvPool::kShared}) {
    FlagEnv env;
    Factory f;
    EnvPool pool(env, f.make(), threads);
    bool thrown = false;
    try {
      auto batch = pool.start(5, [](env::Env&, std::size_t i) {
        if (i == 2) throw std::runtime_error("serial batch job 2");
      });
      batch->wait();
    } catch (const std::runtime_error& e) {
      thrown = true;
      EXPECT_STREQ(e.what(), "serial batch job 2");
    }
    EXPECT_TRUE(thrown) << threads;
  }
}

// The same through the learner: an Env whose step throws during an evaluation episode (the
// first thing Learner::run does) on a serial pool makes run() throw, not crash.
class ThrowingEnv : public FlagEnv {
 public:
  env::StepResult step(const Eigen::VectorXd&) override {
    throw std::runtime_error("ThrowingEnv: step");
  }
};

TEST(EnvPool, LearnerPassesAnEvaluationEpisodesExceptionOn) {
  LearnerConfig c("naive-ga");
  Learner l(c, {1, 1}, 1);
  ThrowingEnv env;
  EXPECT_THROW(l.run(env, 100000), std::runtime_error);
}

// Once a job of a parallel batch has thrown, done() turns true (the jobs the task group cancels
// never run), so a caller that polls done() before wait(), as the learner does, gets the
// exception at once.
TEST(EnvPool, BatchIsDoneAfterAFailedWait) {
  FlagEnv env;
  Factory f;
  EnvPool pool(env, f.make(), 2);
  auto batch = pool.start(10, [&](env::Env&, std::size_t i) {
    if (i == 3) throw std::runtime_error("batch job 3");
  });
  EXPECT_THROW(batch->wait(), std::runtime_error);
  EXPECT_TRUE(batch->done());
}

}  // namespace
}  // namespace crawler::learn
