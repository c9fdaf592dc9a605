// Cem: the cross-entropy method over the policy class's parameters as a learning method
// (`crawler train --method cem`; `crawler search --space policy` is a name for it). Its round is
// learn/search.hpp's CemState, the one implementation of CEM's update (the gait search uses it
// too).
//
// One iteration is one round: `population` candidates drawn from N(m, diag(s^2 + extra^2)) (m
// starts at 0, s at init_stddev), each valued by the mean of `episodes` sampled episodes of
// `episode_steps` steps (population x episodes x episode_steps env steps; the requests are
// candidate 0's episodes, then candidate 1's, ...), then m and s are refit to the elite. The
// extra spread decays linearly from extra_stddev to 0 over the run's budget (the share of it the
// rounds so far spent, at the round's start): the budget comes from MethodContext::budget and is
// kept in the state, so a run resumed to a larger budget keeps the schedule it began with. A
// learner made without one (budget 0: a test, a program that does not say) keeps extra_stddev
// for the whole run.
//
// The best policy is the current mean m (CEM's estimate of the optimum, what the evaluation
// protocol values); its own value is the last elite's mean value (an optimistic estimate: the
// elite were picked on those values; NaN before the first round). Diagnostics: the population
// mean value of the last round.
#pragma once

#include <cstdint>
#include <vector>

#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/learn/search.hpp"
#include "crawler/learn/settings.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

// The defaults are `crawler search --space policy`'s.
struct CemSettings : SettingsBase<CemSettings> {
  int population = 40;
  double elite_fraction = 0.2;
  double smoothing = 0.7;
  double init_stddev = 5.0;
  double extra_stddev = 0.5;
  int episodes = 5;
  int episode_steps = 20;
  void fields(core::FieldVisitor& v) override;
  CemRule rule() const;
  std::uint64_t roundSteps() const;
};

class Cem : public Algorithm {
 public:
  Cem(const CemSettings& settings, const policy::PolicyShape& shape, std::uint64_t budget);

  std::vector<EpisodeRequest> ask(core::Rng& rng) override;
  void tell(std::vector<core::Episode> episodes, core::Rng& rng) override;
  Eigen::VectorXd best() const override { return state_.mean(); }
  double bestValue() const override;
  std::uint64_t nextIterationSteps() const override { return settings_.roundSteps(); }
  Diagnostics diagnostics() const override;
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r) override;

  const CemState& state() const { return state_; }
  std::uint64_t spentSteps() const { return spent_; }  // charged by the rounds so far
  std::uint64_t budget() const { return budget_; }     // the schedule's (kept in the state)

 private:
  CemSettings settings_;
  std::uint64_t budget_;  // MethodContext::budget (0: not said), saved with the state
  CemState state_;
  std::uint64_t spent_ = 0;
};

MethodInfo cemMethod();

}  // namespace crawler::learn
