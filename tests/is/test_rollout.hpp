// One episode of a Gaussian policy, for the IS tests (they sit below lib/crawler/learn, so they do not
// use learn::runEpisode): reset seed and actions from `rng`, every step recorded.
#pragma once

#include "crawler/env/env.hpp"
#include "crawler/core/episode.hpp"
#include "crawler/policy/sigmoid_gaussian.hpp"

namespace crawler::is::testing {

inline core::Episode rollout(env::Env& e, const policy::SigmoidGaussianPolicy& p, int m,
                            core::Rng& rng) {
  core::Episode ep;
  ep.observations.resize(e.spaces().observation.size(), m);
  ep.actions.resize(e.spaces().action.size(), m);
  ep.rewards.resize(m);
  Eigen::VectorXd x = e.reset(rng());
  for (int t = 0; t < m; ++t) {
    ep.observations.col(t) = x;
    ep.actions.col(t) = p.sample(x, rng);
    const env::StepResult r = e.step(ep.actions.col(t));
    ep.rewards(t) = r.reward;
    x = r.observation;
  }
  return ep;
}

}  // namespace crawler::is::testing
