// RandomSearch: the baseline a learning method must beat with the same budget to have learnt
// anything (issue 24's bars are "above random search by more than 2 standard errors"), as a
// learning method (`crawler train --method random-search`).
//
// One iteration is a batch of `candidates` policies drawn as GA-IS draws its initial population
// (every parameter ~ N(0, init_stddev^2), independently of everything seen), each valued by the
// mean of `episodes` sampled episodes of `episode_steps` steps (candidates x episodes x
// episode_steps env steps; candidate 0's episodes first). The best policy is the best valued so
// far (the first of the highest); its own value is that value, an optimistic estimate, since it
// was picked on it. Best-of-N beats the population mean with no learning at all, so the mean of
// random policies (an experiment's "random policy" line) is the weaker baseline. Diagnostics: the
// batch's mean value (population_mean).
#pragma once

#include <cstdint>
#include <vector>

#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/learn/settings.hpp"
#include "crawler/policy/policy.hpp"

namespace crawler::learn {

struct RandomSearchSettings : SettingsBase<RandomSearchSettings> {
  int candidates = 10;
  double init_stddev = 2.0;  // GA-IS's initial population
  int episodes = 1;
  int episode_steps = 20;
  void fields(core::FieldVisitor& v) override;
  std::uint64_t batchSteps() const;
};

class RandomSearch : public Algorithm {
 public:
  RandomSearch(const RandomSearchSettings& settings, const policy::PolicyShape& shape);

  std::vector<EpisodeRequest> ask(core::Rng& rng) override;
  void tell(std::vector<core::Episode> episodes, core::Rng& rng) override;
  Eigen::VectorXd best() const override { return best_; }
  double bestValue() const override { return best_value_; }
  std::uint64_t nextIterationSteps() const override { return settings_.batchSteps(); }
  Diagnostics diagnostics() const override;
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r) override;

 private:
  RandomSearchSettings settings_;
  Eigen::Index parameters_;
  std::vector<Eigen::VectorXd> batch_;  // the asked candidates, until tell()
  Eigen::VectorXd best_;                // zeros before the first batch
  double best_value_;                   // NaN before the first batch
  double batch_mean_;                   // the last batch's mean value (NaN before one)
};

MethodInfo randomSearchMethod();

}  // namespace crawler::learn
