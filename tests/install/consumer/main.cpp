// Uses the installed crawler package: GA-IS on the toy env (the Eigen-only core), a learning
// method of its own registered with learn::registerMethod and trained through the library's
// Learner (evaluation, threads, a checkpoint resumed bit for bit), CMA-ES through crawler::peers
// (pagmo) on a sphere and, when the package has the Bullet env, GA-IS on the default crawler
// URDF, writing its policy.json.
// Prints one line per run; exit 1 when a run did not do what it should.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/env_pool.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/method.hpp"
#ifdef CONSUMER_PEERS
#include "crawler/peers/pagmo_ask_tell.hpp"
#endif
#ifdef CONSUMER_URDF
#include "crawler/env/crawler_env.hpp"
#include "crawler/io/policy_file.hpp"
#include "crawler/robot/robot_model.hpp"
#endif

namespace {

namespace learn = crawler::learn;

// A method outside the library: a (1, lambda) random search around its best policy so far, as
// a consumer would write one. Its settings are a field list (their JSON keys, checkpoint order
// and ranges come from it), its state goes to the checkpoint through save/load.
struct LocalSearchSettings : learn::SettingsBase<LocalSearchSettings> {
  int candidates = 8;
  int episode_steps = 20;
  double spread = 2.0;
  void fields(crawler::core::FieldVisitor& v) override {
    v.visit({"candidates", "policies tried per iteration", 1, 10000}, candidates);
    v.visit({"episode_steps", "M: steps per episode", 1, 100000}, episode_steps);
    v.visit({"spread", "sd of a candidate around the best", 0, 100}, spread);
  }
};

class LocalSearch final : public learn::Algorithm {
 public:
  LocalSearch(const LocalSearchSettings& s, const crawler::policy::PolicyShape& shape)
      : s_(s), n_(shape.parameterCount()), best_(Eigen::VectorXd::Zero(n_)) {}
  std::vector<learn::EpisodeRequest> ask(crawler::core::Rng& rng) override {
    std::vector<learn::EpisodeRequest> out;
    for (int k = 0; k < s_.candidates; ++k) {
      learn::EpisodeRequest q;
      q.parameters = best_;
      for (Eigen::Index i = 0; i < q.parameters.size(); ++i)
        q.parameters[i] += s_.spread * crawler::core::standardNormal(rng);
      q.steps = s_.episode_steps;
      out.push_back(std::move(q));
    }
    asked_ = out;
    return out;
  }
  void tell(std::vector<crawler::core::Episode> episodes, crawler::core::Rng&) override {
    for (std::size_t k = 0; k < episodes.size(); ++k)
      if (!(episodes[k].meanReward() <= value_)) {
        value_ = episodes[k].meanReward();
        best_ = asked_[k].parameters;
      }
  }
  Eigen::VectorXd best() const override { return best_; }
  double bestValue() const override { return value_; }
  std::uint64_t nextIterationSteps() const override {
    return static_cast<std::uint64_t>(s_.candidates) * static_cast<std::uint64_t>(s_.episode_steps);
  }
  void save(crawler::core::BinaryWriter& w) const override {
    w.vec(best_);
    w.f64(value_);
  }
  void load(crawler::core::BinaryReader& r) override {
    best_ = r.vec();
    value_ = r.f64();
    if (best_.size() != n_) r.fail("local-search: the state has the wrong size");
  }

 private:
  LocalSearchSettings s_;
  Eigen::Index n_;
  Eigen::VectorXd best_;
  double value_ = -std::numeric_limits<double>::infinity();
  std::vector<learn::EpisodeRequest> asked_;
};

void registerLocalSearch() {
  learn::MethodInfo m;
  m.name = "local-search";
  m.description = "(1, lambda) random search around the best policy (a consumer's own method)";
  m.iteration = "round";
  m.defaults = [] { return std::make_unique<LocalSearchSettings>(); };
  m.make = [](const learn::MethodContext& ctx) -> std::unique_ptr<learn::Algorithm> {
    return std::make_unique<LocalSearch>(dynamic_cast<const LocalSearchSettings&>(ctx.settings),
                                         ctx.shape);
  };
  m.first_iteration_steps = [](const learn::MethodSettings& s) {
    const auto& l = dynamic_cast<const LocalSearchSettings&>(s);
    return static_cast<std::uint64_t>(l.candidates) * static_cast<std::uint64_t>(l.episode_steps);
  };
  m.describe_first_iteration = [](const learn::MethodSettings&) {
    return std::string("one round");
  };
  learn::registerMethod(std::move(m));
}

// The consumer's method through the library's Learner on 2 threads: it learns on the toy
// crawler (above the initial policy's evaluation), and a run checkpointed half-way and resumed
// ends with the same records, bit for bit, as the run without a stop.
bool ownMethod() {
  registerLocalSearch();
  learn::LearnerConfig config("local-search");
  config.set("candidates", 10);
  config.eval.every = 1000;
  config.eval.episodes = 5;
  const crawler::policy::PolicyShape shape{2, 2};
  crawler::env::ToyCrawlerEnv first;
  learn::EnvPool pool(first, [] { return std::make_unique<crawler::env::ToyCrawlerEnv>(); }, 2);
  auto whole = learn::makeLearner(config, shape, 7);
  whole->run(pool, 20000);
  auto half = learn::makeLearner(config, shape, 7);
  half->run(pool, 10000);
  half->save("consumer-checkpoint.bin");
  auto resumed = learn::Learner::load("consumer-checkpoint.bin");
  resumed->run(pool, 20000);
  const auto& r = whole->records();
  const bool same = r.size() == resumed->records().size() &&
                    r.back().eval_mean == resumed->records().back().eval_mean &&
                    whole->bestParameters() == resumed->bestParameters();
  std::printf("own method: local-search %llu env steps on 2 threads, eval %.3f -> %.3f, resumed "
              "run %s\n",
              static_cast<unsigned long long>(whole->envSteps()), r.front().eval_mean,
              r.back().eval_mean, same ? "identical" : "DIFFERENT");
  return same && r.back().eval_mean > r.front().eval_mean + 0.05 && whole->envSteps() == 20000;
}

bool run(crawler::env::Env& env, std::uint64_t budget, const char* name) {
  crawler::learn::LearnerConfig config;  // GA-IS, the paper's defaults
  config.eval.every = budget;
  const crawler::policy::PolicyShape shape{env.spaces().observation.size(),
                                           env.spaces().action.size()};
  auto learner = crawler::learn::makeLearner(config, shape, 0);
  learner->run(env, budget);
  const auto& last = learner->records().back();
  std::printf("%s: ga-is %llu env steps, %zu records, final eval %.4f\n", name,
              static_cast<unsigned long long>(learner->envSteps()), learner->records().size(),
              last.eval_mean);
  // the budget is a hard cap: spent up to less than one more generation
  return learner->envSteps() <= budget &&
         learner->envSteps() + learner->nextIterationSteps() > budget &&
         learner->records().size() >= 2 &&
         std::isfinite(last.eval_mean);
}

#ifdef CONSUMER_PEERS
// CMA-ES maximising -|x|^2 in 5 dimensions from the corner (1, ..., 1) of the box [-2, 2]^5.
bool peers() {
  crawler::peers::PeerSettings s;
  s.population = 8;
  s.sigma0 = 0.2;
  s.bound = 2.0;
  crawler::peers::PagmoAskTell o(crawler::peers::PeerAlgorithm::Cmaes, s,
                                 std::vector<Eigen::VectorXd>(8, Eigen::VectorXd::Ones(5)), 1);
  for (int g = 0; g < 150; ++g) {
    std::vector<double> values;
    for (const Eigen::VectorXd& x : o.ask()) values.push_back(-x.squaredNorm());
    o.tell(values);
  }
  std::printf("peers: cmaes %llu generations, best value %.3g\n",
              static_cast<unsigned long long>(o.generations()), o.bestValue());
  return o.bestValue() > -1e-6;
}
#endif

}  // namespace

int main() {
  bool ok = true;
  crawler::env::ToyCrawlerEnv toy;
  ok = run(toy, 2000, "toy") && ok;
  ok = ownMethod() && ok;
#ifdef CONSUMER_PEERS
  ok = peers() && ok;
#endif
#ifdef CONSUMER_URDF
  auto model = std::make_shared<const crawler::robot::RobotModel>(
      crawler::robot::loadUrdfFile(CONSUMER_URDF));
  crawler::env::CrawlerEnv env(model);
  ok = run(env, 600, CONSUMER_URDF) && ok;
  crawler::io::PolicyFile p;
  p.shape = {env.spaces().observation.size(), env.spaces().action.size()};
  p.theta = Eigen::VectorXd::Zero(p.shape.parameterCount());
  p.urdf = CONSUMER_URDF;
  crawler::io::writePolicyFile("consumer-policy.json", p);
  ok = crawler::io::loadPolicyFile("consumer-policy.json").theta == p.theta && ok;
#endif
  std::puts(ok ? "consumer: ok" : "consumer: FAILED");
  return ok ? 0 : 1;
}
