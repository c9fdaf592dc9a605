#include "crawler/learn/methods/mgg_ga.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "crawler/core/stats.hpp"
#include "crawler/is/per_decision.hpp"

namespace crawler::learn {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

is::Estimate valueOnly(double v) {
  is::Estimate e;
  e.value = v;
  e.ess = kNaN;
  return e;
}

void gaFields(GaSettings& s, core::FieldVisitor& v) {
  v.visit({"episode_steps", "M: steps per training episode (20 = paper; naive-GA-2 uses 600)", 1,
           1000000},
          s.episode_steps);
  v.visit({"population", "N: GA population", 3, 100000}, s.population);
  v.visit({"children", "C: children per generation", 1, 100000}, s.children);
  v.visit({"init_stddev", "initial policy parameters ~ N(0, s^2) each", 0, 100}, s.init_stddev);
  v.visit({"undx_alpha", "UNDX: sd of the step along the parents' axis, in units of its length", 0,
           100},
          s.undx.alpha);
  v.visit({"undx_beta", "UNDX: sd across the axis times sqrt(n), in units of the distance to p3", 0,
           100},
          s.undx.beta);
  v.visit({"bound",
           "box for the parameters: every initial policy and child is clipped into [-bound, "
           "bound] in each parameter (0 = off, the paper's unbounded space)",
           0, 1e6, {}, 11},
          s.bound);
}

std::uint64_t gaFirstSteps(const GaSettings& g) {
  return std::uint64_t(g.population) * std::uint64_t(g.episode_steps);
}

std::string gaDescribeFirst(const GaSettings& g) {
  return "the first generation (" + std::to_string(g.population) + " x " +
         std::to_string(g.episode_steps) + " = " + std::to_string(gaFirstSteps(g)) + " env steps)";
}

}  // namespace

void GaSettings::fields(core::FieldVisitor& v) {
  gaFields(*this, v);
}

void GaIsSettings::fields(core::FieldVisitor& v) {
  gaFields(*this, v);
  v.visit({"estimator",
           "GA-IS valuation: shelton (whole-episode weights, the paper) or per-decision "
           "(step-prefix weights)",
           0,
           0,
           {"shelton", "per-decision"}},
          estimator);
  v.visit({"archive",
           "experience archive: 0 = the paper's pool (the living population's own episodes); K = "
           "value everything over the last K episodes run (K >= population; shelton only)",
           0, 1000000},
          archive);
  v.visit({"ess_guard", "a child whose ESS is below this may not replace a parent (0 = off)", 0,
           1000000},
          ess_guard);
  v.visit({"ess_target",
           "tempered weights: each IS value's weights w^alpha with the largest alpha in [0, 1] "
           "that reaches this ESS (0 = off, the paper's weights; shelton only)",
           0, 1000000},
          ess_target);
  v.visit({"survivors",
           "what the two survivors do with their fresh episodes: replace (the paper: they take "
           "the parents' slots) or confirm (archive only: one takes its parent's slot only if its "
           "value over the archive, its fresh episode included, is at least the parent's)",
           0,
           0,
           {"replace", "confirm"},
           12},
          survivors);
  v.visit({"recommend_ess",
           "the recommended policy (evaluated, saved): the member with the highest value under "
           "weights tempered to reach this ESS (0 = its own value, the paper; shelton only; "
           "changes no choice the GA makes)",
           0, 1000000, {}, 13},
          recommend_ess);
}

// ---- EpisodeValuation ----

void EpisodeValuation::initialise(std::vector<Eigen::VectorXd> members,
                                  std::vector<core::Episode> episodes) {
  members_ = std::move(members);
  values_.clear();
  for (const core::Episode& e : episodes) values_.push_back(e.meanReward());
}

std::vector<is::Estimate> EpisodeValuation::memberEstimates() const {
  std::vector<is::Estimate> out;
  for (double v : values_) out.push_back(valueOnly(v));
  return out;
}

std::vector<is::Estimate> EpisodeValuation::valueFamily(
    const std::array<int, 2>& parents, const std::vector<Eigen::VectorXd>& children,
    const std::vector<core::Episode>* child_episodes) const {
  std::vector<is::Estimate> out;
  for (int p : parents) out.push_back(valueOnly(values_.at(std::size_t(p))));
  for (std::size_t k = 0; k < children.size(); ++k)
    out.push_back(valueOnly(child_episodes->at(k).meanReward()));
  return out;
}

void EpisodeValuation::replace(int slot, Eigen::VectorXd theta, const is::Estimate& value,
                               core::Episode*) {
  members_.at(std::size_t(slot)) = std::move(theta);
  values_.at(std::size_t(slot)) = value.value;
}

std::pair<int, double> EpisodeValuation::best() const {
  const int b = ga::rankOrder(values_).front();
  return {b, values_[std::size_t(b)]};
}

void EpisodeValuation::save(core::BinaryWriter& w) const {
  w.u64(members_.size());
  for (std::size_t j = 0; j < members_.size(); ++j) {
    w.vec(members_[j]);
    w.f64(values_[j]);
  }
}

void EpisodeValuation::load(core::BinaryReader& r, int population, Eigen::Index parameters) {
  const std::uint64_t n = r.u64();
  if (n != 0 && n != std::uint64_t(population)) r.fail("population size differs from config");
  members_.clear();
  values_.clear();
  for (std::uint64_t j = 0; j < n; ++j) {
    members_.push_back(r.vec());
    if (members_.back().size() != parameters) r.fail("parameter vector of the wrong size");
    values_.push_back(r.f64());
  }
}

// ---- PoolValuation ----

void PoolValuation::initialise(std::vector<Eigen::VectorXd> members,
                               std::vector<core::Episode> episodes) {
  pool_.reset(std::move(members), std::move(episodes));
}

std::vector<is::Estimate> PoolValuation::memberEstimates() const {
  if (estimator_ != Estimator::PerDecision || pool_.size() == 0) return sheltonValues(ess_target_);
  const is::PerDecisionMixture pd(pool_);
  std::vector<is::Estimate> out;
  for (int j = 0; j < pool_.size(); ++j) out.push_back(pd.member(j));
  return out;
}

std::vector<is::Estimate> PoolValuation::sheltonValues(double ess_target) const {
  std::vector<is::Estimate> out;
  if (pool_.size() == 0) return out;
  const Eigen::VectorXd mix = pool_.logMixtures();
  for (int j = 0; j < pool_.size(); ++j)
    out.push_back(is::sheltonIs(pool_.logLikelihoods().col(j), mix, pool_.returns(), ess_target));
  return out;
}

std::vector<is::Estimate> PoolValuation::valueFamily(const std::array<int, 2>& parents,
                                                     const std::vector<Eigen::VectorXd>& children,
                                                     const std::vector<core::Episode>*) const {
  std::vector<is::Estimate> out;
  if (estimator_ == Estimator::PerDecision) {
    const is::PerDecisionMixture pd(pool_);  // once per generation: O(N^2 M)
    for (int p : parents) out.push_back(pd.member(p));
    for (const Eigen::VectorXd& c : children) out.push_back(pd.estimate(c));
    return out;
  }
  const Eigen::VectorXd mix = pool_.logMixtures();
  for (int p : parents)
    out.push_back(is::sheltonIs(pool_.logLikelihoods().col(p), mix, pool_.returns(), ess_target_));
  for (const Eigen::VectorXd& c : children)
    out.push_back(is::sheltonIs(pool_.logLikelihoodsUnder(c), mix, pool_.returns(), ess_target_));
  return out;
}

void PoolValuation::replace(int slot, Eigen::VectorXd theta, const is::Estimate&,
                            core::Episode* fresh_episode) {
  pool_.replace(slot, std::move(theta), std::move(*fresh_episode));
}

std::pair<int, double> firstOfHighest(const std::vector<is::Estimate>& est) {
  std::size_t best = 0;
  double best_v = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < est.size(); ++j) {
    if (est[j].value > best_v) {
      best_v = est[j].value;
      best = j;
    }
  }
  return {static_cast<int>(best), est.at(best).value};
}

std::pair<int, double> PoolValuation::best() const {
  if (recommend_ess_ > 0.0) return firstOfHighest(sheltonValues(recommend_ess_));  // shelton only
  return firstOfHighest(memberEstimates());  // once: O(N^2 M) per-decision
}

is::Estimate PoolValuation::estimate(const Eigen::VectorXd& theta) const {
  if (pool_.size() == 0) return is::Estimate{};
  if (estimator_ == Estimator::PerDecision) return is::PerDecisionMixture(pool_).estimate(theta);
  return is::sheltonIs(pool_.logLikelihoodsUnder(theta), pool_.logMixtures(), pool_.returns(),
                       ess_target_);
}

void writeCache(core::BinaryWriter& w, const is::LikelihoodCache& cache) {
  const is::LikelihoodCache::State s = cache.state();
  w.u64(s.thetas.size());
  for (std::size_t i = 0; i < s.thetas.size(); ++i) {
    w.vec(s.thetas[i]);
    w.episode(s.episodes[i]);
    w.u64(std::uint64_t(s.row_updates[i]));
  }
  w.mat(s.log_lik);
  w.vec(s.row_ref);
  w.vec(s.row_sum);
  w.vec(s.row_peak);
}

is::LikelihoodCache::State readCache(core::BinaryReader& r, std::uint64_t max_slots,
                                     Eigen::Index parameters) {
  is::LikelihoodCache::State s;
  const std::uint64_t n = r.u64();
  if (n > max_slots) r.fail("pool larger than its room (" + std::to_string(max_slots) + ")");
  for (std::uint64_t i = 0; i < n; ++i) {
    s.thetas.push_back(r.vec());
    if (s.thetas.back().size() != parameters) r.fail("parameter vector of the wrong size");
    s.episodes.push_back(r.episode());
    s.row_updates.push_back(r.i32());
  }
  s.log_lik = r.mat();
  s.row_ref = r.vec();
  s.row_sum = r.vec();
  s.row_peak = r.vec();
  return s;
}

void PoolValuation::save(core::BinaryWriter& w) const {
  writeCache(w, pool_);
}

void PoolValuation::load(core::BinaryReader& r, int population, Eigen::Index parameters) {
  pool_.restore(readCache(r, std::uint64_t(population), parameters));
}

// ---- MggGa ----

MggGa::MggGa(const GaSettings& settings, std::unique_ptr<FamilyValuation> valuation,
             policy::PolicyShape shape, core::Rng& rng)
    : settings_(settings),
      valuation_(std::move(valuation)),
      shape_(shape),
      last_ess_mean_(kNaN),
      last_ess_min_(kNaN) {
  for (int j = 0; j < settings_.population; ++j) {
    Eigen::VectorXd t(shape_.parameterCount());
    for (Eigen::Index k = 0; k < t.size(); ++k)
      t(k) = settings_.init_stddev * core::standardNormal(rng);
    initial_.push_back(clipped(std::move(t)));
  }
}

Eigen::VectorXd MggGa::clipped(Eigen::VectorXd theta) const {
  if (settings_.bound > 0.0) theta = theta.cwiseMax(-settings_.bound).cwiseMin(settings_.bound);
  return theta;
}

std::vector<Eigen::VectorXd> MggGa::population() const {
  if (!initialised_) return initial_;
  std::vector<Eigen::VectorXd> out;
  for (int j = 0; j < valuation_->size(); ++j) out.push_back(valuation_->member(j));
  return out;
}

std::vector<is::Estimate> MggGa::memberEstimates() const {
  if (!initialised_) return {};
  return valuation_->memberEstimates();
}

Eigen::VectorXd MggGa::best() const {
  if (!initialised_) return initial_.front();
  return valuation_->member(valuation_->best().first);
}

double MggGa::bestValue() const {
  if (!initialised_) return kNaN;
  return valuation_->best().second;
}

bool MggGa::observeValuations(ValuationObserver observer) {
  if (valuation_->runsChildren()) return false;
  setGenerationObserver([observer = std::move(observer)](const GenerationInfo& g) {
    ValuedCandidates v;
    v.iteration = g.generation;
    v.candidates = g.children;
    for (const is::Estimate& e : g.child_estimates) {
      v.values.push_back(e.value);
      v.ess.push_back(e.ess);
    }
    observer(v);
  });
  return true;
}

std::uint64_t MggGa::nextIterationSteps() const {
  if (!initialised_) return gaFirstSteps(settings_);
  const auto m = static_cast<std::uint64_t>(settings_.episode_steps);
  return valuation_->runsChildren() ? m * static_cast<std::uint64_t>(settings_.children) : 2 * m;
}

std::vector<EpisodeRequest> MggGa::requests(const std::vector<Eigen::VectorXd>& thetas) const {
  std::vector<EpisodeRequest> out;
  for (const Eigen::VectorXd& t : thetas) out.push_back({t, settings_.episode_steps, {}});
  return out;
}

const Eigen::VectorXd& MggGa::familyMember(int family_index) const {
  return family_index < 2 ? pending_.parent_parameters[std::size_t(family_index)]
                          : pending_.children[std::size_t(family_index - 2)];
}

std::vector<EpisodeRequest> MggGa::ask(core::Rng& rng) {
  if (!initialised_) return requests(initial_);
  pending_ = GenerationInfo{};
  pending_.generation = generation_ + 1;
  pending_.parents = ga::pickParents(valuation_->size(), rng);
  pending_.parent_parameters = {valuation_->member(pending_.parents[0]),
                                valuation_->member(pending_.parents[1])};
  pending_.children = ga::undxChildren(pending_.parent_parameters[0], pending_.parent_parameters[1],
                                       valuation_->member(pending_.parents[2]), settings_.children,
                                       settings_.undx, rng);
  for (Eigen::VectorXd& c : pending_.children) c = clipped(std::move(c));
  if (valuation_->runsChildren()) return requests(pending_.children);
  valueAndSelect(nullptr, rng);
  return requests({familyMember(pending_.survivors.best), familyMember(pending_.survivors.second)});
}

void MggGa::valueAndSelect(const std::vector<core::Episode>* child_episodes, core::Rng& rng) {
  pending_values_ = valuation_->valueFamily({pending_.parents[0], pending_.parents[1]},
                                            pending_.children, child_episodes);
  std::vector<double> values;
  for (const is::Estimate& e : pending_values_) values.push_back(e.value);
  pending_.parent_estimates = {pending_values_[0], pending_values_[1]};
  pending_.child_estimates.assign(pending_values_.begin() + 2, pending_values_.end());
  if (!valuation_->runsChildren()) {
    double ess_sum = 0.0, ess_min = std::numeric_limits<double>::infinity();
    for (const is::Estimate& e : pending_.child_estimates) {
      ess_sum += e.ess;
      ess_min = std::min(ess_min, e.ess);
    }
    last_ess_mean_ = ess_sum / double(pending_.child_estimates.size());
    last_ess_min_ = ess_min;
  }
  // The parents and every child the valuation lets replace a parent (the ESS guard) compete.
  std::vector<int> eligible = {0, 1};
  for (std::size_t k = 0; k < pending_.child_estimates.size(); ++k) {
    if (valuation_->mayReplace(pending_.child_estimates[k]))
      eligible.push_back(int(k) + 2);
    else
      ++guard_excluded_;
  }
  if (eligible.size() == values.size()) {
    pending_.survivors = ga::selectSurvivors(values, rng);
  } else {
    std::vector<double> competing;
    for (int f : eligible) competing.push_back(values[std::size_t(f)]);
    const ga::Survivors s = ga::selectSurvivors(competing, rng);
    pending_.survivors = {eligible[std::size_t(s.best)], eligible[std::size_t(s.second)]};
  }
  ++generation_;
  if (observer_) observer_(pending_);
}

void MggGa::tell(std::vector<core::Episode> episodes, core::Rng& rng) {
  if (!initialised_) {
    valuation_->initialise(std::move(initial_), std::move(episodes));
    initial_.clear();
    initialised_ = true;
    return;
  }
  if (valuation_->runsChildren()) {
    valueAndSelect(&episodes, rng);
    const ga::Survivors chosen = pending_.survivors;
    valuation_->replace(pending_.parents[0], familyMember(chosen.best),
                        pending_values_[std::size_t(chosen.best)], nullptr);
    valuation_->replace(pending_.parents[1], familyMember(chosen.second),
                        pending_values_[std::size_t(chosen.second)], nullptr);
  } else {
    const ga::Survivors s = pending_.survivors;
    valuation_->replace(pending_.parents[0], familyMember(s.best),
                        pending_values_[std::size_t(s.best)], &episodes.at(0));
    valuation_->replace(pending_.parents[1], familyMember(s.second),
                        pending_values_[std::size_t(s.second)], &episodes.at(1));
  }
  pending_ = GenerationInfo{};
  pending_values_.clear();
}

Diagnostics MggGa::diagnostics() const {
  Diagnostics d = {{"ess_mean", last_ess_mean_},
                   {"ess_min", last_ess_min_},
                   {"guard_excluded", double(guard_excluded_)}};
  if (initialised_) {
    d.push_back({"experience", double(valuation_->experience())});
    std::vector<double> v;
    for (const is::Estimate& e : valuation_->memberEstimates()) v.push_back(e.value);
    d.push_back({"population_mean", core::mean(v)});
  }
  return d;
}

void MggGa::save(core::BinaryWriter& w) const {
  w.u64(initialised_ ? 1 : 0);
  w.u64(generation_);
  w.f64(last_ess_mean_);
  w.f64(last_ess_min_);
  w.u64(guard_excluded_);
  w.u64(initial_.size());
  for (const auto& t : initial_) w.vec(t);
  valuation_->save(w);
}

void MggGa::load(core::BinaryReader& r) {
  initialised_ = r.u64() != 0;
  generation_ = r.u64();
  last_ess_mean_ = r.f64();
  last_ess_min_ = r.f64();
  guard_excluded_ = r.u64();
  const std::uint64_t ni = r.u64();
  if (ni > std::uint64_t(settings_.population)) r.fail("initial population too large");
  initial_.clear();
  for (std::uint64_t k = 0; k < ni; ++k) {
    initial_.push_back(r.vec());
    if (initial_.back().size() != shape_.parameterCount())
      r.fail("parameter vector of the wrong size");
  }
  valuation_->load(r, settings_.population, shape_.parameterCount());
  if (initialised_ != (valuation_->size() > 0) || initialised_ == (ni > 0))
    r.fail("inconsistent GA state");
}

// ---- registration ----

MethodInfo gaIsMethod() {
  MethodInfo m;
  m.name = "ga-is";
  m.description = "the paper's GA with importance sampling: children valued from the pool";
  m.iteration = "generation";
  m.task_cost = 2.0;  // the importance-sampling valuation beside the env steps (experiments)
  m.examined_by_figure6 = true;
  m.defaults = [] { return std::make_unique<GaIsSettings>(); };
  m.make = [](const MethodContext& ctx) -> std::unique_ptr<Algorithm> {
    const policy::PolicyShape& shape = ctx.shape;
    const auto& g = dynamic_cast<const GaIsSettings&>(ctx.settings);
    std::unique_ptr<FamilyValuation> valuation;
    if (g.archive > 0 && g.archive < g.population)
      throw std::invalid_argument("ga-is: archive " + std::to_string(g.archive) +
                                  " must hold at least the population (" +
                                  std::to_string(g.population) + " episodes)");
    if (g.archive > 0 && g.estimator != "shelton")
      throw std::invalid_argument("ga-is: the archive works with estimator shelton only");
    if (g.ess_target > 0.0 && g.estimator != "shelton")
      throw std::invalid_argument("ga-is: tempered weights (ess_target) work with estimator "
                                  "shelton only");
    if (g.recommend_ess > 0.0 && g.estimator != "shelton")
      throw std::invalid_argument("ga-is: recommend_ess works with estimator shelton only");
    if (g.survivors == "confirm" && g.archive == 0)
      throw std::invalid_argument("ga-is: survivors confirm works with an archive only (archive "
                                  "K >= population)");
    if (g.archive > 0) {
      valuation = std::make_unique<ArchiveValuation>(shape, g.archive, g.ess_guard, g.ess_target,
                                                     g.survivors == "confirm", g.recommend_ess);
    } else {
      const auto estimator = g.estimator == "per-decision" ? PoolValuation::Estimator::PerDecision
                                                           : PoolValuation::Estimator::Shelton;
      valuation = std::make_unique<PoolValuation>(shape, estimator, g.ess_guard, g.ess_target,
                                                  g.recommend_ess);
    }
    return std::make_unique<MggGa>(g, std::move(valuation), shape, ctx.rng);
  };
  m.first_iteration_steps = [](const MethodSettings& s) {
    return gaFirstSteps(dynamic_cast<const GaSettings&>(s));
  };
  m.describe_first_iteration = [](const MethodSettings& s) {
    return gaDescribeFirst(dynamic_cast<const GaSettings&>(s));
  };
  return m;
}

MethodInfo naiveGaMethod() {
  MethodInfo m;
  m.name = "naive-ga";
  m.description = "the paper's naive GA: every child valued by one episode of its own";
  m.iteration = "generation";
  m.defaults = [] { return std::make_unique<GaSettings>(); };
  m.make = [](const MethodContext& ctx) -> std::unique_ptr<Algorithm> {
    return std::make_unique<MggGa>(dynamic_cast<const GaSettings&>(ctx.settings),
                                   std::make_unique<EpisodeValuation>(), ctx.shape, ctx.rng);
  };
  m.first_iteration_steps = [](const MethodSettings& s) {
    return gaFirstSteps(dynamic_cast<const GaSettings&>(s));
  };
  m.describe_first_iteration = [](const MethodSettings& s) {
    return gaDescribeFirst(dynamic_cast<const GaSettings&>(s));
  };
  return m;
}

}  // namespace crawler::learn
