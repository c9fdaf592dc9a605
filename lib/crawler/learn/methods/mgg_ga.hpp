// MggGa: the paper's real-coded GA (UNDX crossover, MGG generation alternation), with the way
// a generation's family is valued as a strategy (FamilyValuation). One generation step serves
// both of the paper's methods:
//
//   ga-is (3.3), PoolValuation: children and both parents are valued by importance sampling
//     over the episodes the population already ran (Shelton's multi-policy weighted IS, one
//     weight per whole episode, or the same mixture weights per step prefix,
//     is::PerDecisionMixture). The two survivors then run one fresh episode each (2 M env steps
//     per generation), so every pool slot's episode comes from its own policy.
//   naive-ga (2.2, Figure 1), EpisodeValuation: every child runs one M-step episode and is valued
//     by its mean reward per step (C M env steps per generation); parents keep the value of the
//     episode they were valued by.
//
// Iteration 0 runs the N random initial policies (parameters ~ N(0, init_stddev^2)) one episode
// each. A generation: pick parents p1, p2 and secondary p3; UNDX makes C children; the family
// (p1, p2, children) is valued; MGG keeps the best of the family and a linear-ranking roulette
// pick of the rest, which replace p1 and p2. The best policy is the member with the highest
// current value.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "crawler/ga/mgg.hpp"
#include "crawler/ga/undx.hpp"
#include "crawler/is/likelihood_cache.hpp"
#include "crawler/learn/algorithm.hpp"
#include "crawler/learn/method.hpp"
#include "crawler/learn/settings.hpp"

namespace crawler::learn {

// naive-ga's settings (paper 4.3 defaults); ga-is adds its estimator.
struct GaSettings : SettingsBase<GaSettings> {
  int population = 30;     // N
  int children = 10;       // C per generation
  int episode_steps = 20;  // M: steps of every training episode
  // initial parameters ~ N(0, init_stddev^2) each. The paper gives no value; 2 measured best on
  // the default crawler (README, "What limited learning"): with 1 the initial policies are all
  // near-uniform noise (sigma ~ 0.6, means ~ 0.5) and the naive GA never leaves the random level.
  double init_stddev = 2.0;
  ga::UndxConfig undx;  // alpha = 0.5, beta = 0.35
  // Box for the parameters, [-bound, bound] in each (0 = off: the paper's unbounded space).
  // Every initial policy and every child is clipped into it. Without a box, in a class whose
  // actions pass through sigmoids, the population drifts to |theta| of 19 to 113 (the
  // periodic class on quadruped12: README), where every mean is saturated at 0 or 1 and UNDX's
  // steps, scaled by the parents' distances, are as wide as the drift. CMA-ES and xNES search
  // the box [-10, 10] (learn/methods/pagmo_peers.cpp). A setting of checkpoint format 11: an
  // older file reads with 0. Measured on that robot, the box alone did not help: the sampled
  // value moved from 0.35 to 0.43 cm/step over 8 seeds, and no mean action walked (README, "A
  // box for the GA, and less noise").
  double bound = 0.0;
  void fields(core::FieldVisitor& v) override;
};

struct GaIsSettings : GaSettings {
  std::string estimator = "shelton";  // "shelton" or "per-decision"
  // Experience archive (ArchiveValuation): 0 = the paper's pool, the living population's own
  // episodes; K >= population keeps the last K episodes the GA ran (every generation's
  // survivors'), and every member and child is valued over all of them.
  int archive = 0;
  // ESS guard: a child whose ESS is below this may not replace a parent (0 = off).
  double ess_guard = 0.0;
  // Tempered weights (is::temperedWeightedIs): every IS value's weights are tempered just
  // enough to reach this ESS (0 = off: the paper's weights; shelton only).
  double ess_target = 0.0;
  // What the two survivors do with their fresh episodes: "replace" (the paper: they take the
  // parents' slots) or "confirm" (archive only: a survivor's episode joins the archive, and the
  // survivor takes its parent's slot only if its value over the archive, that episode included,
  // is at least the parent's; otherwise the parent stays). Where the children's ESS is about 1
  // (many joints), a child's IS value is in effect its nearest parent's episode, so "replace"
  // lets a random child of the better parent displace it; "confirm" keeps what a real episode
  // does not support out of the population, at no extra env cost.
  std::string survivors = "replace";
  // The recommended policy (best(): what is evaluated, saved and rendered) is the member with the
  // highest value under weights tempered to reach this ESS (0 = the GA's own value, the paper's
  // best). Where the children's ESS is about 1, every member's own value is in effect one
  // episode's return, so the member with the highest is the luckiest (the winner's curse);
  // tempered to 10, a member's value pools the ~10 archive episodes nearest it. It changes no
  // choice the GA makes: a run's population and episodes are the same bits with any setting.
  // shelton only; a setting of checkpoint format 13 (an older file reads with 0).
  double recommend_ess = 0.0;
  std::unique_ptr<MethodSettings> clone() const override {
    return std::make_unique<GaIsSettings>(*this);
  }
  void fields(core::FieldVisitor& v) override;
};

// One generation as the GA saw it: for the Figure-6 experiment (children's IS values against
// actually running them) and for diagnostics.
struct GenerationInfo {
  std::uint64_t generation = 0;  // 1 for the first generation after initialisation
  std::array<int, 3> parents{};  // pool slots: primary 1, primary 2, secondary
  std::array<Eigen::VectorXd, 2> parent_parameters;
  std::array<is::Estimate, 2> parent_estimates;  // naive GA: their stored values (no ESS)
  std::vector<Eigen::VectorXd> children;
  std::vector<is::Estimate> child_estimates;  // IS value and ESS (naive GA: episode value)
  ga::Survivors survivors;                    // family indices: 0, 1 = parents, 2.. = children
};
using GenerationObserver = std::function<void(const GenerationInfo&)>;

// How a generation's family is valued, and what the population keeps to value it with.
class FamilyValuation {
 public:
  virtual ~FamilyValuation() = default;
  // True: children are valued by running them, one episode each (their episodes come to
  // valueFamily). False: they are valued from stored experience, and the survivors then run a
  // fresh episode each (they come to replace).
  virtual bool runsChildren() const = 0;
  // The initial population and its episodes.
  virtual void initialise(std::vector<Eigen::VectorXd> members,
                          std::vector<core::Episode> episodes) = 0;
  virtual int size() const = 0;
  virtual const Eigen::VectorXd& member(int j) const = 0;
  // The current value of every member.
  virtual std::vector<is::Estimate> memberEstimates() const = 0;
  // The values of the family: parents (slots) first, then the children; `child_episodes` holds
  // the children's episodes when runsChildren().
  virtual std::vector<is::Estimate> valueFamily(
      const std::array<int, 2>& parents, const std::vector<Eigen::VectorXd>& children,
      const std::vector<core::Episode>* child_episodes) const = 0;
  // A survivor takes `slot`: its value in the family and, unless runsChildren(), its fresh
  // episode.
  virtual void replace(int slot, Eigen::VectorXd theta, const is::Estimate& value,
                       core::Episode* fresh_episode) = 0;
  // The member with the highest current value, and that value.
  virtual std::pair<int, double> best() const = 0;
  // Whether a child valued `child` may replace a parent (the ESS guard).
  virtual bool mayReplace(const is::Estimate& /*child*/) const { return true; }
  // Episodes the valuation holds (diagnostics).
  virtual int experience() const { return size(); }
  virtual void save(core::BinaryWriter& w) const = 0;
  virtual void load(core::BinaryReader& r, int population, Eigen::Index parameters) = 0;
};

// The naive GA's: a member's value is the mean reward of the one episode it was valued by.
class EpisodeValuation : public FamilyValuation {
 public:
  bool runsChildren() const override { return true; }
  void initialise(std::vector<Eigen::VectorXd> members,
                  std::vector<core::Episode> episodes) override;
  int size() const override { return static_cast<int>(members_.size()); }
  const Eigen::VectorXd& member(int j) const override { return members_.at(std::size_t(j)); }
  std::vector<is::Estimate> memberEstimates() const override;
  std::vector<is::Estimate> valueFamily(
      const std::array<int, 2>& parents, const std::vector<Eigen::VectorXd>& children,
      const std::vector<core::Episode>* child_episodes) const override;
  void replace(int slot, Eigen::VectorXd theta, const is::Estimate& value,
               core::Episode* fresh_episode) override;
  std::pair<int, double> best() const override;  // ga::rankOrder's first
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r, int population, Eigen::Index parameters) override;

 private:
  std::vector<Eigen::VectorXd> members_;
  std::vector<double> values_;
};

// GA-IS's: values are importance-sampling estimates over the pool of the members' own episodes
// (is::LikelihoodCache; one new column per child, O(C N M)).
class PoolValuation : public FamilyValuation {
 public:
  enum class Estimator { Shelton, PerDecision };
  PoolValuation(policy::PolicyShape shape, Estimator estimator, double ess_guard = 0.0,
                double ess_target = 0.0, double recommend_ess = 0.0)
      : estimator_(estimator),
        ess_guard_(ess_guard),
        ess_target_(ess_target),
        recommend_ess_(recommend_ess),
        pool_(shape) {}
  bool runsChildren() const override { return false; }
  void initialise(std::vector<Eigen::VectorXd> members,
                  std::vector<core::Episode> episodes) override;
  int size() const override { return pool_.size(); }
  const Eigen::VectorXd& member(int j) const override { return pool_.theta(j); }
  std::vector<is::Estimate> memberEstimates() const override;
  std::vector<is::Estimate> valueFamily(
      const std::array<int, 2>& parents, const std::vector<Eigen::VectorXd>& children,
      const std::vector<core::Episode>* child_episodes) const override;
  void replace(int slot, Eigen::VectorXd theta, const is::Estimate& value,
               core::Episode* fresh_episode) override;
  std::pair<int, double> best() const override;  // the first of the highest
  bool mayReplace(const is::Estimate& child) const override { return !(child.ess < ess_guard_); }
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r, int population, Eigen::Index parameters) override;

  Estimator estimator() const { return estimator_; }
  const is::LikelihoodCache& pool() const { return pool_; }
  // The IS value of any policy against the pool.
  is::Estimate estimate(const Eigen::VectorXd& theta) const;

 private:
  // Every member's Shelton value over the pool, weights tempered to `ess_target` (0 = off).
  std::vector<is::Estimate> sheltonValues(double ess_target) const;

  Estimator estimator_;
  double ess_guard_;
  double ess_target_;     // tempered weights (0 = off)
  double recommend_ess_;  // best()'s tempered weights (0 = the members' own values)
  is::LikelihoodCache pool_;
};

// GA-IS with an experience archive: the last `capacity` episodes the GA ran (the initial
// population's, then every generation's survivors'), each with the policy that ran it, in an
// is::LikelihoodCache used as a ring (a new episode replaces the oldest once it is full). Every
// value, children's and members' alike, is Shelton's estimate over the whole archive: the
// weight of episode i under a policy is Pr(h_i | theta) / sum_k Pr(h_i | theta_k), the sum over
// the archive's behaviour policies (the balance heuristic over everything that produced the
// data). A member is re-valued as the archive changes, so a lucky episode of its own stops
// protecting it once its neighbours' episodes say otherwise. The members' log-likelihoods of the
// archive's episodes are kept as columns (one entry per new episode and member, O(N M)); a
// child costs one column, O(K M); a new episode one row and one column of the archive, O(K M).
// Every likelihood here comes from the batch kernel (is/batch_likelihood.hpp: float, vectorised)
// where the policy class has one, so the archive's values differ from the reference kernel's in
// the float rounding (~1e-5 nats per episode); the paper's pool keeps the reference.
class ArchiveValuation : public FamilyValuation {
 public:
  ArchiveValuation(policy::PolicyShape shape, int capacity, double ess_guard,
                   double ess_target = 0.0, bool confirm = false, double recommend_ess = 0.0);
  bool runsChildren() const override { return false; }
  void initialise(std::vector<Eigen::VectorXd> members,
                  std::vector<core::Episode> episodes) override;
  int size() const override { return static_cast<int>(members_.size()); }
  const Eigen::VectorXd& member(int j) const override;
  std::vector<is::Estimate> memberEstimates() const override;
  std::vector<is::Estimate> valueFamily(
      const std::array<int, 2>& parents, const std::vector<Eigen::VectorXd>& children,
      const std::vector<core::Episode>* child_episodes) const override;
  // With `confirm`: the fresh episode joins the archive as data (run by `theta`), and `theta`
  // takes the slot only if its value over the archive so grown is at least the slot's member's
  // value over it; otherwise the member stays (rejected() counts these).
  void replace(int slot, Eigen::VectorXd theta, const is::Estimate& value,
               core::Episode* fresh_episode) override;
  // The first of the highest (with recommend_ess: of the highest tempered values).
  std::pair<int, double> best() const override;
  bool mayReplace(const is::Estimate& child) const override { return !(child.ess < ess_guard_); }
  int experience() const override { return archive_.size(); }
  bool confirms() const { return confirm_; }
  // Survivors `confirm` kept out since this object was made (not checkpointed).
  std::uint64_t rejected() const { return rejected_; }
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r, int population, Eigen::Index parameters) override;

  const is::LikelihoodCache& archive() const { return archive_; }
  int capacity() const { return capacity_; }
  // log Pr(h_i | member j) for the archive's episodes i (its size).
  Eigen::VectorXd memberLogLikelihoods(int j) const;
  // The IS value of any policy against the archive.
  is::Estimate estimate(const Eigen::VectorXd& theta) const;

 private:
  // Every member's value over the archive, weights tempered to `ess_target` (0 = off).
  std::vector<is::Estimate> memberValues(double ess_target) const;
  // `column`: log Pr(h_i | theta) over the archive as it is.
  // Returns the archive slot it took.
  int addEpisode(const Eigen::VectorXd& theta, core::Episode episode,
                 const Eigen::VectorXd& column);
  is::Estimate valueOfColumn(const Eigen::VectorXd& log_target,
                             const Eigen::VectorXd& log_mixture) const;

  policy::PolicyShape shape_;
  int capacity_;
  double ess_guard_;
  double ess_target_;  // tempered weights (0 = off)
  bool confirm_;
  double recommend_ess_;  // best()'s tempered weights (0 = the members' own values)
  std::uint64_t rejected_ = 0;
  is::LikelihoodCache archive_;
  int oldest_ = 0;  // the slot the next episode replaces once the archive is full
  std::vector<is::KernelPolicy> members_;  // prepared for the archive's kernel
  Eigen::MatrixXd member_lik_;  // capacity x N: (i, j) = log Pr(h_i | member j)
  // The last family's children and their columns, so a child that survives is not evaluated
  // again, and the archive slots changed since (their entries are refreshed). Never saved: a
  // column recomputed after a resume has the same bits.
  mutable std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> valued_;
  mutable std::vector<int> changed_;
};

class MggGa : public Algorithm {
 public:
  // The initial population is drawn from `rng`.
  MggGa(const GaSettings& settings, std::unique_ptr<FamilyValuation> valuation,
        policy::PolicyShape shape, core::Rng& rng);

  std::vector<EpisodeRequest> ask(core::Rng& rng) override;
  void tell(std::vector<core::Episode> episodes, core::Rng& rng) override;
  Eigen::VectorXd best() const override;
  double bestValue() const override;
  std::uint64_t nextIterationSteps() const override;
  Diagnostics diagnostics() const override;
  void save(core::BinaryWriter& w) const override;
  void load(core::BinaryReader& r) override;

  // Called after each generation's valuation and selection, before the survivors' episodes.
  void setGenerationObserver(GenerationObserver observer) { observer_ = std::move(observer); }
  // The children's estimates through the generation observer, when they are estimates (GA-IS:
  // the valuation does not run them); the naive GA runs its children: false.
  bool observeValuations(ValuationObserver observer) override;

  bool initialised() const { return initialised_; }
  std::vector<Eigen::VectorXd> population() const;
  // The members' current values (empty before initialisation).
  std::vector<is::Estimate> memberEstimates() const;
  const FamilyValuation& valuation() const { return *valuation_; }
  // The valuation as its own class; throws std::invalid_argument otherwise.
  template <class V>
  const V& valuationAs() const {
    if (const V* v = dynamic_cast<const V*>(valuation_.get())) return *v;
    throw std::invalid_argument("MggGa: the valuation is of another class");
  }

 private:
  std::vector<EpisodeRequest> requests(const std::vector<Eigen::VectorXd>& thetas) const;
  // Values the family, selects the survivors and, for a valuation that runs its children, puts
  // them in place (the others get theirs when their fresh episodes come back).
  void valueAndSelect(const std::vector<core::Episode>* child_episodes, core::Rng& rng);
  const Eigen::VectorXd& familyMember(int family_index) const;
  Eigen::VectorXd clipped(Eigen::VectorXd theta) const;  // into the box (settings_.bound)

  GaSettings settings_;
  std::unique_ptr<FamilyValuation> valuation_;
  policy::PolicyShape shape_;
  bool initialised_ = false;
  std::uint64_t generation_ = 0;
  double last_ess_mean_, last_ess_min_;
  std::uint64_t guard_excluded_ = 0;      // children the ESS guard kept out of selection
  std::vector<Eigen::VectorXd> initial_;  // population before iteration 0
  // The generation between ask() and tell() (never checkpointed: checkpoints are taken between
  // iterations).
  GenerationInfo pending_;
  std::vector<is::Estimate> pending_values_;
  GenerationObserver observer_;
};

// The first member with the highest value, and that value (est not empty).
std::pair<int, double> firstOfHighest(const std::vector<is::Estimate>& est);

// A pool's whole state in a checkpoint (both IS valuations), and back: readCache fails `r` on
// more than `max_slots` slots or a parameter vector of another size.
void writeCache(core::BinaryWriter& w, const is::LikelihoodCache& cache);
is::LikelihoodCache::State readCache(core::BinaryReader& r, std::uint64_t max_slots,
                                     Eigen::Index parameters);

// The methods' MethodInfo (methods/method_list.inc).
MethodInfo gaIsMethod();
MethodInfo naiveGaMethod();

}  // namespace crawler::learn
