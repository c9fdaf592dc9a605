#include "crawler/learn/env_pool.hpp"

#include <exception>
#include <utility>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace crawler::learn {

struct EnvPool::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

EnvPool::EnvPool(env::Env& env) : first_(env) {
  free_.push_back(&first_);
}

EnvPool::EnvPool(env::Env& env, env::EnvFactory make, int threads)
    : first_(env), make_(std::move(make)), threads_(threads) {
  if (threads < 0) throw std::invalid_argument("EnvPool: threads must be >= 0");
  parallel_ = make_ && threads != 1;
  if (!parallel_) threads_ = 1;
  if (parallel_ && threads_ >= 2) arena_ = std::make_unique<Arena>(threads_);
  free_.push_back(&first_);
}

EnvPool::~EnvPool() = default;

env::Env* EnvPool::acquire() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      env::Env* e = free_.back();
      free_.pop_back();
      return e;
    }
  }
  std::unique_ptr<env::Env> e = make_();  // outside the lock: building a world takes a while
  if (!e) throw std::runtime_error("EnvPool: the env factory returned no env");
  env::Env* p = e.get();
  std::lock_guard<std::mutex> lock(mutex_);
  made_.push_back(std::move(e));
  return p;
}

void EnvPool::release(env::Env* e) {
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(e);
}

void EnvPool::forEachInOrder(std::size_t n,
                             const std::function<void(env::Env&, std::size_t)>& job) {
  if (!parallel_) {
    for (std::size_t i = 0; i < n; ++i) job(first_, i);
    return;
  }
  // a background Batch may hold some of the Envs meanwhile
  env::Env* e = acquire();
  try {
    for (std::size_t i = 0; i < n; ++i) job(*e, i);
  } catch (...) {
    release(e);
    throw;
  }
  release(e);
}

void EnvPool::forEach(std::size_t n, const std::function<void(env::Env&, std::size_t)>& job) {
  if (!parallel_ || n <= 1) {
    forEachInOrder(n, job);
    return;
  }
  auto body = [&] {
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(
          std::size_t{0}, n,
          [&](std::size_t i) {
            env::Env* e = acquire();
            try {
              job(*e, i);
            } catch (...) {
              release(e);
              throw;
            }
            release(e);
          },
          tbb::simple_partitioner());
    });
  };
  if (arena_)
    arena_->arena.execute(body);
  else
    body();
}

struct EnvPool::Batch::Impl {
  EnvPool* pool = nullptr;
  std::function<void(env::Env&, std::size_t)> job;
  std::atomic<std::size_t> left{0};
  tbb::task_group group;
  bool waited = false;
  std::atomic<bool> failed{false};  // a job threw: the group cancels the jobs not yet started
  std::exception_ptr error;         // a serial or shared batch's, kept for wait()
};

EnvPool::Batch::~Batch() {
  try {
    wait();
  } catch (...) {
  }
}

bool EnvPool::Batch::done() const {
  // waited: ended, also when a job threw (TBB then cancels the jobs not yet started)
  return impl_->waited || impl_->failed.load(std::memory_order_acquire) ||
         impl_->left.load(std::memory_order_acquire) == 0;
}

void EnvPool::Batch::wait() {
  if (impl_->waited) {
    if (impl_->error) std::rethrow_exception(std::exchange(impl_->error, nullptr));
    return;
  }
  impl_->waited = true;
  impl_->pool->arena_->arena.execute([&] { impl_->group.wait(); });
}

std::unique_ptr<EnvPool::Batch> EnvPool::start(std::size_t n,
                                               std::function<void(env::Env&, std::size_t)> job) {
  std::unique_ptr<Batch> b(new Batch);
  b->impl_ = std::make_unique<Batch::Impl>();
  Batch::Impl& impl = *b->impl_;
  impl.pool = this;
  impl.job = std::move(job);
  if (!arena_) {
    // serial, or the caller's arena: there a thread waiting for a background job could take an
    // unrelated task (a whole run of an experiment) meanwhile, so the jobs run here, isolated;
    // a job's exception is kept for wait(), as a background job's is
    impl.waited = true;
    try {
      forEach(n, impl.job);
    } catch (...) {
      impl.error = std::current_exception();
    }
    return b;
  }
  impl.left = n;
  auto spawn = [&] {
    for (std::size_t i = 0; i < n; ++i)
      impl.group.run([this, &impl, i] {
        env::Env* e = acquire();
        try {
          impl.job(*e, i);
        } catch (...) {
          release(e);
          impl.failed.store(true, std::memory_order_release);
          impl.left.fetch_sub(1, std::memory_order_acq_rel);
          throw;
        }
        release(e);
        impl.left.fetch_sub(1, std::memory_order_acq_rel);
      });
  };
  arena_->arena.execute(spawn);
  return b;
}

}  // namespace crawler::learn
