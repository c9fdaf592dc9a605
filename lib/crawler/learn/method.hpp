// The learning methods: each one is a MethodInfo (its name, settings and how to build its
// Algorithm), defined in its own file under lib/crawler/learn/methods/ and registered by one line
// in lib/crawler/learn/methods/method_list.inc, or, outside the library, by registerMethod().
// Everything else (the `crawler train --method` choices and
// flags, experiment configs, policy.json, checkpoints, Python) takes the list from here.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "crawler/core/random.hpp"
#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/settings.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

// What a method's factory is given to build a fresh Algorithm.
struct MethodContext {
  const MethodSettings& settings;    // validated, of the method's own type
  const policy::PolicyShape& shape;  // the parameter space
  core::Rng& rng;                    // the learner stream: a method's initial draws come from it
  // The env steps the run is made for (Learner's budget: `crawler train --steps`, an
  // experiment's steps, Python's steps=), for a method whose schedule depends on it (CEM's extra
  // noise decays linearly to 0 over it); 0 when the caller did not say (a method then falls back
  // to a schedule of its own and says so in its header). A learner restored from a checkpoint
  // builds its method with budget 0 and then load()s the method's state: a method that uses the
  // budget keeps it in that state (Cem does), so a resumed run keeps the schedule it began with,
  // also when it resumes to a larger budget, and the checkpoints of methods that do not use it
  // do not depend on it.
  std::uint64_t budget = 0;
};

struct MethodInfo {
  std::string name;         // "ga-is": --method, JSON "method", checkpoints
  std::string description;  // one line
  std::string iteration;    // what one iteration is called: "generation", "episode"
  std::function<std::unique_ptr<MethodSettings>()> defaults;
  // A fresh algorithm (MethodContext: its settings, shape, the learner stream its initial
  // draws come from, and the run's budget).
  std::function<std::unique_ptr<Algorithm>(const MethodContext& context)> make;
  // The env steps of a fresh algorithm's first iteration, and the same in words: "the first
  // generation (30 x 20 = 600 env steps)".
  std::function<std::uint64_t(const MethodSettings& settings)> first_iteration_steps;
  std::function<std::string(const MethodSettings& settings)> describe_first_iteration;
  // An experiment's run of this method costs about task_cost times one whose time is its env
  // steps (GA-IS: 2, its importance-sampling valuation): the experiment starts the costly runs
  // first, so the last to finish is short.
  double task_cost = 1.0;
  // Figure 6 examines this method when an experiment names none: its Algorithm values
  // candidates by estimate (Algorithm::observeValuations).
  bool examined_by_figure6 = false;
  // The method's own diagnostic columns (curve.csv after the shared ones and the fault counts,
  // Python's curve keys), each filled from the value of that name in Algorithm::diagnostics():
  // adding a diagnostic is one entry here and one value there, in the method's file.
  std::vector<DiagnosticColumn> diagnostics;
};

// The diagnostic columns every method's records have, so that every curve.csv has the columns
// it always had: population_mean (the population's mean own value), ess_mean and ess_min (the
// last generation's children's ESS), NaN when a method gives none; experience (the episodes
// GA-IS's estimates use) and guard_excluded (children its ESS guard kept out so far), 0.
const std::vector<DiagnosticColumn>& sharedDiagnostics();
// Their positions in Record::diagnostics.
enum SharedDiagnostic : std::size_t {
  kPopulationMean = 0,
  kEssMean,
  kEssMin,
  kExperience,
  kGuardExcluded,
  kSharedDiagnostics
};
// The shared columns' missing values (a Record's diagnostics before it is filled).
std::vector<double> missingDiagnostics();
// A method's diagnostic columns: the shared ones, then its own.
std::vector<DiagnosticColumn> diagnosticColumns(const MethodInfo& method);
// `given` (Algorithm::diagnostics()) as one value per column of diagnosticColumns(method), the
// column's missing value where none is given; std::logic_error naming the method and the name
// for a value of a column the method does not declare.
std::vector<double> diagnosticValues(const MethodInfo& method, const Diagnostics& given);

// Every method, in registration order: the shipped ones, then those registered.
const std::deque<MethodInfo>& methods();
// Adds a method of the caller's own (a program linking crawler::learn): from then on
// LearnerConfig, makeLearner, checkpoints (Learner::load finds it by name), io::TrainingRun and
// the experiment take it as a shipped one, with the driver's budget, evaluation, records,
// threads and checkpoints. Register at start-up, before any thread looks methods up.
// std::invalid_argument when the name is taken, one of its functions is missing or a diagnostic
// column's name is another column's.
void registerMethod(MethodInfo method);
// The method called `name`; throws std::invalid_argument listing the known names.
const MethodInfo& findMethod(const std::string& name);
std::vector<std::string> methodNames();

}  // namespace crawler::learn
