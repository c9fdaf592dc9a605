// Uses the installed crawler package: GA-IS on the toy env (the Eigen-only core), CMA-ES through
// crawler::peers (pagmo) on a sphere and, when the package has the Bullet env, GA-IS on the
// default crawler URDF, writing its policy.json.
// Prints one line per run; exit 1 when a run did not do what it should.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "crawler/env/toy_env.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/peers/pagmo_ask_tell.hpp"
#ifdef CONSUMER_URDF
#include "crawler/env/crawler_env.hpp"
#include "crawler/io/policy_file.hpp"
#include "crawler/robot/robot_model.hpp"
#endif

namespace {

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

}  // namespace

int main() {
  bool ok = true;
  crawler::env::ToyCrawlerEnv toy;
  ok = run(toy, 2000, "toy") && ok;
  ok = peers() && ok;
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
