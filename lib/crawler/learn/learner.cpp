#include "crawler/learn/learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "crawler/core/stats.hpp"
#include "crawler/learn/rollout.hpp"

namespace crawler::learn {

namespace {

constexpr std::uint64_t kMaxDiagnostics = 1000;  // per record, in a checkpoint

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("LearnerConfig." + field + " " + what);
}

}  // namespace

void writeRecord(BinaryWriter& w, const Record& r, std::uint32_t version) {
  w.u64(r.env_steps);
  w.u64(r.eval_env_steps);
  w.u64(r.iteration);
  w.f64(r.eval_mean);
  w.f64(r.eval_std);
  w.f64(r.best_value);
  w.u64(r.episodes);
  w.u64(r.faulted_episodes);
  w.u64(r.eval_faulted);
  if (version >= 10) {
    w.u64(r.fell_episodes);
    w.u64(r.eval_fell);
  }
  w.u64(r.diagnostics.size());
  for (double v : r.diagnostics) w.f64(v);
}

Record readRecord(BinaryReader& rd, std::uint32_t version) {
  Record r;
  r.env_steps = rd.u64();
  r.eval_env_steps = rd.u64();
  r.iteration = rd.u64();
  r.eval_mean = rd.f64();
  r.eval_std = rd.f64();
  r.best_value = rd.f64();
  r.episodes = rd.u64();
  r.faulted_episodes = rd.u64();
  r.eval_faulted = rd.u64();
  if (version >= 10) {
    r.fell_episodes = rd.u64();
    r.eval_fell = rd.u64();
  }
  const std::uint64_t n = rd.u64();
  if (n < kSharedDiagnostics || n > kMaxDiagnostics) rd.fail("implausible diagnostic count");
  r.diagnostics.assign(static_cast<std::size_t>(n), 0.0);
  for (double& v : r.diagnostics) v = rd.f64();
  return r;
}

LearnerConfig::LearnerConfig() : LearnerConfig("ga-is") {}

LearnerConfig::LearnerConfig(const std::string& method)
    : method_(method), settings_(findMethod(method).defaults()) {}

LearnerConfig::LearnerConfig(const LearnerConfig& o)
    : eval(o.eval), method_(o.method_), settings_(o.settings_->clone()) {}

LearnerConfig& LearnerConfig::operator=(const LearnerConfig& o) {
  if (this != &o) {
    eval = o.eval;
    method_ = o.method_;
    settings_ = o.settings_->clone();
  }
  return *this;
}

LearnerConfig::~LearnerConfig() = default;

const MethodInfo& LearnerConfig::info() const {
  return findMethod(method_);
}

void LearnerConfig::validate() const {
  // the same ranges as the flags (--eval-every, --eval-episodes, --eval-steps)
  if (eval.every < 1 || eval.every > std::uint64_t(kMaxBudgetSteps))
    bad("eval.every", "must be in [1, " + std::to_string(kMaxBudgetSteps) + "]");
  if (eval.episodes < 1 || eval.episodes > kMaxEvalEpisodes)
    bad("eval.episodes", "must be in [1, " + std::to_string(kMaxEvalEpisodes) + "]");
  if (eval.episode_steps < 1 || eval.episode_steps > kMaxEpisodeSteps)
    bad("eval.episode_steps", "must be in [1, " + std::to_string(kMaxEpisodeSteps) + "]");
  try {
    core::validateFields(*settings_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("LearnerConfig: " + method_ + " " + e.what());
  }
}

bool Record::operator==(const Record& o) const {
  return env_steps == o.env_steps && eval_env_steps == o.eval_env_steps &&
         iteration == o.iteration && sameBits(eval_mean, o.eval_mean) &&
         sameBits(eval_std, o.eval_std) && sameBits(best_value, o.best_value) &&
         diagnostics.size() == o.diagnostics.size() &&
         std::equal(diagnostics.begin(), diagnostics.end(), o.diagnostics.begin(),
                    [](double a, double b) { return sameBits(a, b); }) &&
         episodes == o.episodes && faulted_episodes == o.faulted_episodes &&
         eval_faulted == o.eval_faulted && fell_episodes == o.fell_episodes &&
         eval_fell == o.eval_fell;
}

Learner::Learner(const LearnerConfig& config, policy::PolicyShape shape, std::uint64_t seed,
                 std::uint64_t budget)
    : config_(config),
      shape_(shape),
      seed_(seed),
      rng_(core::mixSeed(seed, core::stream::kLearner)),
      eval_rng_(core::mixSeed(seed, core::stream::kEvaluation)) {
  config_.validate();
  if (shape_.observation_size < 1 || shape_.action_size < 1)
    throw std::invalid_argument("Learner: policy shape needs S >= 1 and J >= 1");
  algorithm_ = config_.info().make(MethodContext{config_.settings(), shape_, rng_, budget});
}

bool Learner::run(env::Env& env, std::uint64_t budget, const RecordSink& sink,
                  std::uint64_t max_iterations) {
  EnvPool serial(env);
  return run(serial, budget, sink, max_iterations);
}

bool Learner::run(EnvPool& pool, std::uint64_t budget, const RecordSink& sink,
                  std::uint64_t max_iterations) {
  return runIterations(pool, budget, sink, max_iterations, {});
}

bool Learner::run(EnvPool& pool, std::uint64_t budget, const RecordSink& sink,
                  const std::function<bool()>& keep_going) {
  return runIterations(pool, budget, sink, std::numeric_limits<std::uint64_t>::max(), keep_going);
}

// An evaluation in flight: the record as of its due point (all but the episodes' results), its
// policy and episode seeds fixed then, its episodes running in the background.
struct Learner::Evaluation {
  Record record;
  std::unique_ptr<policy::Policy> policy;
  std::vector<EpisodeSeeds> seeds;
  std::vector<EpisodeOutcome> runs;
  std::unique_ptr<EnvPool::Batch> batch;
};

std::unique_ptr<Learner::Evaluation> Learner::startEvaluation(EnvPool& pool) {
  auto ev = std::make_unique<Evaluation>();
  Record& r = ev->record;
  r.env_steps = env_steps_;
  r.iteration = iterations_;
  r.best_value = bestValue();
  r.diagnostics = diagnosticValues(config_.info(), algorithm_->diagnostics());
  r.episodes = episodes_;
  r.faulted_episodes = faulted_episodes_;
  r.fell_episodes = fell_episodes_;
  ev->policy = shape_.make(bestParameters());
  // the layout of runEpisodes (learn/rollout.hpp), on the evaluation stream
  ev->seeds = drawEpisodeSeeds(eval_rng_, config_.eval.episodes);
  ev->runs.resize(ev->seeds.size());
  Evaluation& e = *ev;
  const int steps = config_.eval.episode_steps;
  ev->batch = pool.start(e.seeds.size(), [&e, steps](env::Env& env, std::size_t k) {
    core::Rng action_rng(e.seeds[k].actions);
    e.runs[k] = outcomeOf(runEpisode(env, *e.policy, steps, e.seeds[k].reset, action_rng));
  });
  return ev;
}

void Learner::finishEvaluation(Evaluation& ev, const RecordSink& sink) {
  ev.batch->wait();
  const EpisodeValues t = tally(ev.runs);
  eval_steps_ += t.env_steps;
  Record r = ev.record;
  r.eval_env_steps = eval_steps_;
  r.eval_mean = t.mean();
  r.eval_std = core::sampleStddev(t.values, r.eval_mean);
  r.eval_faulted = std::uint64_t(t.faulted);
  r.eval_fell = std::uint64_t(t.fell);
  records_.push_back(r);
  if (sink) sink(r);
}

bool Learner::runIterations(EnvPool& pool, std::uint64_t budget, const RecordSink& sink,
                            std::uint64_t max_iterations, const std::function<bool()>& keep_going) {
  const env::Env& env = pool.first();
  if (env.spaces().observation.size() != shape_.observation_size ||
      env.spaces().action.size() != shape_.action_size)
    throw std::invalid_argument(
        "Learner::run: env " + env.describe() + " does not match the policy shape S=" +
        std::to_string(shape_.observation_size) + ", J=" + std::to_string(shape_.action_size));
  if (iterations_ == 0 && !nextIterationFits(budget))
    throw std::invalid_argument("a budget of " + std::to_string(budget) +
                                " env steps does not cover " + describeFirstIteration(config_));
  // At most one evaluation in flight: on a parallel pool its episodes run beside the next
  // iterations (they depend on nothing the learner does after its due point), and its record is
  // emitted when they are done, before any later record and before run() returns. A record is
  // emitted (and the sink saves a checkpoint) only where nothing is in flight and the due check
  // of the current state is still to come, so a checkpoint resumes exactly: run() begins with
  // that check.
  std::unique_ptr<Evaluation> pending;
  auto settle = [&] {
    if (!pending) return;
    finishEvaluation(*pending, sink);
    pending.reset();
  };
  if (records_.empty()) {
    next_eval_ = config_.eval.every;
    pending = startEvaluation(pool);
    if (pending->batch->done()) settle();
  }
  for (std::uint64_t done = 0;; ++done) {
    if (pending && pending->batch->done()) settle();
    if (env_steps_ >= next_eval_) {
      settle();
      while (env_steps_ >= next_eval_) next_eval_ += config_.eval.every;
      pending = startEvaluation(pool);
      if (pending->batch->done()) settle();  // a serial pool ran it in start()
    }
    if (done >= max_iterations || !nextIterationFits(budget)) break;
    if (done > 0 && keep_going && !keep_going()) break;
    iterate(pool);
    ++iterations_;
  }
  settle();
  const bool finished = !nextIterationFits(budget);
  if (finished && records_.back().env_steps != env_steps_) {
    pending = startEvaluation(pool);
    settle();
  }
  return finished;
}

void Learner::iterate(EnvPool& pool) {
  const std::vector<EpisodeRequest> requests = algorithm_->ask(rng_);
  // every episode's seeds before any runs (learn/rollout.hpp), so the threads change nothing
  const std::vector<EpisodeSeeds> seeds = drawEpisodeSeeds(rng_, static_cast<int>(requests.size()));
  std::vector<core::Episode> episodes(requests.size());
  auto one = [&](env::Env& env, std::size_t k) {
    core::Rng action_rng(seeds[k].actions);
    episodes[k] = runRequest(env, shape_, requests[k], seeds[k].reset, action_rng);
  };
  const bool online = std::any_of(requests.begin(), requests.end(),
                                  [](const EpisodeRequest& q) { return bool(q.after_step); });
  if (online) {
    // an after_step hook changes the learner as the episode runs: one at a time, in order
    pool.forEachInOrder(requests.size(), one);
  } else {
    pool.forEach(requests.size(), one);
  }
  for (const core::Episode& e : episodes) {
    env_steps_ += std::uint64_t(e.length());
    ++episodes_;
    faulted_episodes_ += e.faulted ? 1 : 0;
    fell_episodes_ += e.fell ? 1 : 0;
  }
  algorithm_->tell(std::move(episodes), rng_);
}

std::uint64_t firstIterationSteps(const LearnerConfig& c) {
  return c.info().first_iteration_steps(c.settings());
}

std::string describeFirstIteration(const LearnerConfig& c) {
  return c.info().describe_first_iteration(c.settings());
}

void writeConfig(BinaryWriter& w, const LearnerConfig& c, std::uint32_t version) {
  w.str(c.method());
  w.u64(c.eval.every);
  w.i64(c.eval.episodes);
  w.i64(c.eval.episode_steps);
  core::writeFields(w, c.settings(), version);
}

LearnerConfig readConfig(BinaryReader& r, std::uint32_t version) {
  std::unique_ptr<LearnerConfig> c;
  try {
    c = std::make_unique<LearnerConfig>(r.str());
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  c->eval.every = r.u64();
  c->eval.episodes = r.i32();
  c->eval.episode_steps = r.i32();
  core::readFields(r, c->settings(), version);
  return *c;
}

bool sameConfig(const LearnerConfig& a, const LearnerConfig& b) {
  BinaryWriter wa, wb;
  writeConfig(wa, a);
  writeConfig(wb, b);
  return wa.bytes() == wb.bytes();
}

std::string Learner::serialize(std::uint32_t version) const {
  if (version < kOldestCheckpointVersion || version > kCheckpointVersion)
    throw std::invalid_argument("Learner::serialize: no checkpoint format " +
                                std::to_string(version));
  BinaryWriter w;
  writeConfig(w, config_, version);
  w.str(shape_.policy_class->name());
  w.i64(shape_.observation_size);
  w.i64(shape_.action_size);
  w.u64(seed_);
  w.rng(rng_);
  w.rng(eval_rng_);
  w.u64(env_steps_);
  w.u64(eval_steps_);
  w.u64(iterations_);
  w.u64(next_eval_);
  w.u64(episodes_);
  w.u64(faulted_episodes_);
  if (version >= 10) w.u64(fell_episodes_);
  w.u64(records_.size());
  for (const Record& r : records_) writeRecord(w, r, version);
  algorithm_->save(w);
  return w.bytes();
}

void Learner::save(const std::string& path) const {
  writeCheckpointFile(path, serialize());
}

namespace {
// Whether a run of this method and class computes other values under this program than under
// the version that wrote its checkpoint (learn/checkpoint.hpp): before version 9, GA-IS over an
// experience archive in the periodic class valued with the double-precision reference.
bool changedSince(std::uint32_t version, const LearnerConfig& config,
                  const policy::PolicyShape& shape) {
  if (version >= 9 || shape.policy_class != &policy::findPolicyClass("periodic-gaussian"))
    return false;
  for (const core::Field& f : core::listFields(config.settings()))
    if (f.spec.name == std::string("archive") && std::holds_alternative<int>(f.value) &&
        std::get<int>(f.value) > 0)
      return true;
  return false;
}
}  // namespace

std::unique_ptr<Learner> Learner::deserialize(const std::string& bytes, const std::string& source,
                                              std::uint32_t version) {
  BinaryReader r(bytes, source);
  const LearnerConfig config = readConfig(r, version);
  policy::PolicyShape shape;
  try {
    shape.policy_class = &policy::findPolicyClass(r.str());
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  shape.observation_size = r.i32();
  shape.action_size = r.i32();
  if (shape.observation_size < 1 || shape.observation_size > 100000 || shape.action_size < 1 ||
      shape.action_size > 100000)
    r.fail("implausible policy shape");
  if (changedSince(version, config, shape))  // not corrupt: r.fail would say so
    throw CheckpointError(source + ": checkpoint format version " + std::to_string(version) +
                          " holds GA-IS over an experience archive in the periodic class, whose "
                          "likelihoods this program computes with the batch kernel (that one "
                          "used the reference), so it cannot continue the run exactly: start "
                          "the run again");
  const std::uint64_t seed = r.u64();
  std::unique_ptr<Learner> l;
  try {
    l = makeLearner(config, shape, seed);  // budget 0: the method's state says its own
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("bad configuration: ") + e.what());
  }
  r.rng(l->rng_);
  r.rng(l->eval_rng_);
  l->env_steps_ = r.u64();
  l->eval_steps_ = r.u64();
  l->iterations_ = r.u64();
  l->next_eval_ = r.u64();
  l->episodes_ = r.u64();
  l->faulted_episodes_ = r.u64();
  if (version >= 10) l->fell_episodes_ = r.u64();
  const std::uint64_t n = r.u64();
  if (n > bytes.size()) r.fail("record count larger than the file");
  for (std::uint64_t k = 0; k < n; ++k) l->records_.push_back(readRecord(r, version));
  try {
    l->algorithm_->load(r);
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  if (!r.atEnd()) r.fail("trailing bytes after the learner state");
  return l;
}

std::unique_ptr<Learner> Learner::load(const std::string& path) {
  std::uint32_t version = 0;
  std::string bytes = readCheckpointFile(path, &version);
  return deserialize(bytes, path, version);
}

std::unique_ptr<Learner> makeLearner(const LearnerConfig& config, policy::PolicyShape shape,
                                     std::uint64_t seed, std::uint64_t budget) {
  return std::make_unique<Learner>(config, shape, seed, budget);
}

}  // namespace crawler::learn
