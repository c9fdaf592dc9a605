// Algorithm: a learning method as an ask/tell optimiser of policy parameters. The driver
// (learn::Learner) runs any Algorithm against an Env: it asks for the episodes of the next
// iteration, runs them, tells the algorithm what they gave, and owns everything else once for
// every method: the budget, evaluation records, fault counts, progress and checkpoints.
//
// An Algorithm never sees an Env and owns no random engine: ask() and tell() draw from the
// learner stream the driver passes in (the same stream the driver draws each episode's reset
// and action seeds from, between ask() and the episodes: learn/rollout.hpp), so a run is a
// deterministic function of the seed. An Algorithm is built (learn/method.hpp's MethodInfo::make)
// from a MethodContext that also names the run's budget, for a method whose schedule depends on
// it (CEM's extra spread); the driver still decides when the budget is spent.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "crawler/core/binary_io.hpp"
#include "crawler/core/episode.hpp"
#include "crawler/core/random.hpp"

namespace crawler::learn {

// One episode an algorithm wants run: its policy's parameters for `steps` decisions (fewer when
// the physics faults: the episode then ends at the faulting step and is worth 0).
struct EpisodeRequest {
  Eigen::VectorXd parameters;
  int steps = 0;
  // Online methods (SGA) learn during the episode: called after every step with the observation
  // the action was chosen in, the action and the step's reward (as the env gave it); returns the
  // parameters that act from the next step on. Empty for methods that learn between episodes.
  std::function<const Eigen::VectorXd&(const Eigen::VectorXd& x, int t, const Eigen::VectorXd& a,
                                       double reward)>
      after_step;  // x and a at decision t of the episode
};

// What a record shows of an algorithm's state: named values. A name is one of the shared
// diagnostic columns (learn/method.hpp: sharedDiagnostics(), the columns every curve.csv has) or
// one the method declares (MethodInfo::diagnostics); a column the algorithm leaves out shows its
// missing value (NaN, or 0 for a count).
struct Diagnostic {
  std::string name;
  double value = 0.0;
};
using Diagnostics = std::vector<Diagnostic>;

// A diagnostic column of the records (curve.csv's header, Python's curve keys).
struct DiagnosticColumn {
  std::string name;
  double missing = std::numeric_limits<double>::quiet_NaN();  // when no value is given
};

// Candidates a method valued without running them (GA-IS's children, valued by importance
// sampling over the episodes it already ran): what Figure 6 checks against real episodes.
struct ValuedCandidates {
  std::uint64_t iteration = 0;                // 1 for the first iteration after initialisation
  std::vector<Eigen::VectorXd> candidates;    // their policy parameters
  std::vector<double> values, ess;            // the method's value of each, and its ESS
};
using ValuationObserver = std::function<void(const ValuedCandidates&)>;

class Algorithm {
 public:
  virtual ~Algorithm() = default;

  // The episodes of the next iteration (a generation, an episode), in the order they are run.
  // Each ask() is followed by exactly one tell() with their episodes, in the same order.
  virtual std::vector<EpisodeRequest> ask(core::Rng& rng) = 0;
  virtual void tell(std::vector<core::Episode> episodes, core::Rng& rng) = 0;

  // The best policy by the algorithm's own value, and that value (NaN while it has none).
  virtual Eigen::VectorXd best() const = 0;
  virtual double bestValue() const = 0;
  // The most env steps the next ask() will request (the budget admits an iteration only whole).
  virtual std::uint64_t nextIterationSteps() const = 0;
  virtual Diagnostics diagnostics() const { return {}; }
  // A method that values candidates by estimate calls `observer` once an iteration, while it
  // values them, and returns true; the others return false (the default) and never call it.
  virtual bool observeValuations(ValuationObserver observer) {
    (void)observer;
    return false;
  }

  // The whole state, for checkpoints: load(save()) continues bit for bit.
  virtual void save(core::BinaryWriter& w) const = 0;
  virtual void load(core::BinaryReader& r) = 0;  // r.fail() on an inconsistent state
};

}  // namespace crawler::learn
