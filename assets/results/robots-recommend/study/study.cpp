// The population study behind recommend_ess (README, "A recommendation by tempered value"):
// every member of a GA-IS-over-an-archive trial's final population (its checkpoint.bin), its
// value over the archive and its true value (EPISODES sampled episodes of 20 steps in the
// default env, the same seeds for every member). EPISODES = 0: instead of the true values, the
// members' values tempered to ESS 2, 5, 10, 20, 30 and 50. Built against the installed package:
//   cmake -S . -B b -DCMAKE_PREFIX_PATH=PREFIX && make -C b
//   b/study robots/quadruped8.urdf RUN/quadruped8/METHOD/trial_0/checkpoint.bin 20 TAG
// TAG (robot,seed,method,trial) starts each CSV line; summarise.py turns the lines of every
// trial (o1.csv, o2.csv with 20; t.csv with 0) into population-study.csv.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include "crawler/env/crawler_env.hpp"
#include "crawler/is/estimators.hpp"
#include "crawler/learn/learner.hpp"
#include "crawler/learn/methods/mgg_ga.hpp"
#include "crawler/learn/rollout.hpp"
#include "crawler/robot/robot_model.hpp"
using namespace crawler;
int main(int argc, char** argv) {
  if (argc < 5) { std::cerr << "study URDF CHECKPOINT EPISODES TAG\n"; return 2; }
  auto model = std::make_shared<const robot::RobotModel>(robot::loadUrdfFile(argv[1]));
  env::CrawlerEnv env(model, env::CrawlerEnvConfig{});
  auto learner = learn::Learner::load(argv[2]);
  const int E = std::atoi(argv[3]);
  const auto& ga = learner->algorithmAs<learn::MggGa>();
  const auto& av = ga.valuationAs<learn::ArchiveValuation>();
  const auto& arch = av.archive();
  const Eigen::VectorXd mix = arch.logMixtures();
  const Eigen::VectorXd ret = arch.returns();
  const int bestj = av.best().first;
  for (int j = 0; j < av.size(); ++j) {
    const Eigen::VectorXd col = av.memberLogLikelihoods(j);
    is::Estimate e0 = is::sheltonIs(col, mix, ret, 0.0);
    is::Estimate e3 = is::sheltonIs(col, mix, ret, 3.0);
    is::Estimate e10 = is::sheltonIs(col, mix, ret, 10.0);
    int own = 0; double own_sum = 0;
    for (int i = 0; i < arch.size(); ++i)
      if (arch.theta(i) == av.member(j)) { ++own; own_sum += ret(i); }
    if (E == 0) {
      std::printf("%s,%d", argv[4], j);
      for (double t : {2.0, 5.0, 10.0, 20.0, 30.0, 50.0}) std::printf(",%.6f", is::sheltonIs(col, mix, ret, t).value);
      std::printf("\n");
      continue;
    }
    auto pol = learner->shape().make(av.member(j));
    core::Rng rng(12345);
    auto run = learn::runEpisodes(env, *pol, E, 20, rng);
    std::printf("%s,%d,%d,%.6f,%.4f,%.6f,%.6f,%d,%.6f,%.6f\n", argv[4], j, j == bestj, e0.value,
                e0.ess, e3.value, e10.value, own, own ? own_sum / own : NAN, run.mean());
  }
  std::printf("#%s,final_eval,%.6f\n", argv[4], learner->records().back().eval_mean);
}
