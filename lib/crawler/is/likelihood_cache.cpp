#include "crawler/is/likelihood_cache.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace crawler::is {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kRebaseNats = 300.0;
constexpr double kCancelFraction = 0.25;
}  // namespace

LikelihoodCache::LikelihoodCache(policy::PolicyShape shape, int capacity, LikelihoodKernel kernel)
    : shape_(shape),
      kernel_(kernel == LikelihoodKernel::batch && batchKernelSupports(shape)
                  ? LikelihoodKernel::batch
                  : LikelihoodKernel::reference),
      columns_(shape.observation_size, shape.action_size),
      rows_(shape.observation_size, shape.action_size) {
  if (capacity < 0) throw std::invalid_argument("LikelihoodCache: negative capacity");
  store_.resize(capacity, capacity);
}

KernelPolicy LikelihoodCache::prepare(const Eigen::VectorXd& theta) const {
  KernelPolicy p{shape_.make(theta), nullptr};
  if (kernel_ == LikelihoodKernel::batch) p.batch = std::make_shared<const BatchPolicy>(*p.policy);
  return p;
}

Eigen::VectorXd LikelihoodCache::logLikelihoodsUnder(const KernelPolicy& p) const {
  if (kernel_ == LikelihoodKernel::batch) return batchLogLikelihoods(*p.batch, columns_);
  Eigen::VectorXd out(size());
  for (int i = 0; i < size(); ++i) out(i) = p.policy->logProbEpisode(episodes_[std::size_t(i)]);
  return out;
}

Eigen::VectorXd LikelihoodCache::logLikelihoodsOf(const std::vector<const KernelPolicy*>& policies,
                                                  const core::Episode& episode) const {
  if (kernel_ == LikelihoodKernel::batch) {
    std::vector<const BatchPolicy*> batch;
    for (const KernelPolicy* p : policies) batch.push_back(p->batch.get());
    return batchLogLikelihoods(batch, episode);
  }
  Eigen::VectorXd out(Eigen::Index(policies.size()));
  for (std::size_t j = 0; j < policies.size(); ++j)
    out(Eigen::Index(j)) = policies[j]->policy->logProbEpisode(episode);
  return out;
}

double LikelihoodCache::logLikelihood(const KernelPolicy& p, const core::Episode& episode) const {
  if (kernel_ == LikelihoodKernel::batch) return batchLogLikelihood(*p.batch, episode);
  return p.policy->logProbEpisode(episode);
}

void LikelihoodCache::setEpisodes() {
  columns_.clear();
  rows_.clear();
  if (kernel_ != LikelihoodKernel::batch) return;
  int longest = 0;
  for (std::size_t i = 0; i < episodes_.size(); ++i) {
    columns_.set(int(i), episodes_[i]);
    rows_.set(int(i), *policies_[i].batch);
    longest = std::max(longest, episodes_[i].length());
  }
  rows_.setPhaseSteps(longest);  // the rows' phases, once (PolicyRowStore::setPhaseSteps)
}

void LikelihoodCache::reserveSlots(int n) {
  if (n <= store_.rows()) return;
  Eigen::MatrixXd grown(n, n);
  grown.topLeftCorner(size(), size()) = logLikelihoods();  // before size() changes
  store_.swap(grown);
}

void LikelihoodCache::reset(std::vector<Eigen::VectorXd> thetas,
                            std::vector<core::Episode> episodes) {
  if (thetas.size() != episodes.size())
    throw std::invalid_argument("LikelihoodCache::reset: thetas and episodes differ in number");
  policies_.clear();
  for (auto& t : thetas) policies_.push_back(prepare(t));
  episodes_ = std::move(episodes);
  setEpisodes();
  const int n = size();
  returns_.resize(n);
  for (int i = 0; i < n; ++i) returns_(i) = episodes_[std::size_t(i)].meanReward();
  const Eigen::MatrixXd full = recomputeMatrix();
  if (store_.rows() < n) store_.resize(n, n);  // the old entries are not needed
  lik() = full;
  row_ref_.resize(n);
  row_sum_.resize(n);
  row_peak_.resize(n);
  row_updates_.assign(std::size_t(n), 0);
  for (int i = 0; i < n; ++i) resumRow(i);
}

Eigen::MatrixXd LikelihoodCache::recomputeMatrix() const {
  const int n = size();
  Eigen::MatrixXd m(n, n);
  for (int j = 0; j < n; ++j) m.col(j) = logLikelihoodsUnder(policies_[std::size_t(j)]);
  return m;
}

Eigen::VectorXd LikelihoodCache::recomputeLogMixtures() const {
  Eigen::VectorXd out(size());
  for (int i = 0; i < size(); ++i) out(i) = logSumExp(logLikelihoods().row(i).transpose());
  return out;
}

void LikelihoodCache::resumRow(int i) {
  const auto row = logLikelihoods().row(i);
  const double ref = row.maxCoeff();
  row_ref_(i) = ref;
  row_sum_(i) = ref == kNegInf ? 0.0 : (row.array() - ref).exp().sum();
  row_peak_(i) = row_sum_(i);
  row_updates_[std::size_t(i)] = 0;
  ++row_resums_;
}

void LikelihoodCache::updateRowEntry(int i, double old_value, double new_value) {
  const double ref = row_ref_(i);
  if (ref == kNegInf || new_value - ref > kRebaseNats || ++row_updates_[std::size_t(i)] >= size()) {
    resumRow(i);
    return;
  }
  const double added = row_sum_(i) + std::exp(new_value - ref);
  row_peak_(i) = std::max(row_peak_(i), added);
  const double s = added - std::exp(old_value - ref);
  if (!(s > kCancelFraction * row_peak_(i))) {
    resumRow(i);
    return;
  }
  row_sum_(i) = s;
}

void LikelihoodCache::replace(int slot, Eigen::VectorXd theta, core::Episode episode) {
  if (slot < 0 || slot >= size()) throw std::out_of_range("LikelihoodCache::replace: bad slot");
  put(slot, std::move(theta), std::move(episode), nullptr);
}

void LikelihoodCache::replace(int slot, Eigen::VectorXd theta, core::Episode episode,
                              const Eigen::VectorXd& column) {
  if (slot < 0 || slot >= size()) throw std::out_of_range("LikelihoodCache::replace: bad slot");
  if (column.size() != size()) throw std::invalid_argument("LikelihoodCache: column size");
  put(slot, std::move(theta), std::move(episode), &column);
}

void LikelihoodCache::append(Eigen::VectorXd theta, core::Episode episode) {
  put(size(), std::move(theta), std::move(episode), nullptr);
}

void LikelihoodCache::append(Eigen::VectorXd theta, core::Episode episode,
                             const Eigen::VectorXd& column) {
  if (column.size() != size()) throw std::invalid_argument("LikelihoodCache: column size");
  put(size(), std::move(theta), std::move(episode), &column);
}

// slot == size(): a new slot. The old pair's terms leave the rows' sums, the new policy's enter.
void LikelihoodCache::put(int slot, Eigen::VectorXd theta, core::Episode episode,
                          const Eigen::VectorXd* column) {
  const int old_n = size();
  const bool grow = slot == old_n;
  if (grow) {
    if (old_n + 1 > store_.rows()) reserveSlots(std::max(2 * old_n, old_n + 1));
    policies_.push_back(prepare(theta));
    episodes_.push_back(std::move(episode));
    returns_.conservativeResize(old_n + 1);
    row_ref_.conservativeResize(old_n + 1);
    row_sum_.conservativeResize(old_n + 1);
    row_peak_.conservativeResize(old_n + 1);
    row_updates_.push_back(0);
  } else {
    policies_[std::size_t(slot)] = prepare(theta);
    episodes_[std::size_t(slot)] = std::move(episode);
  }
  if (kernel_ == LikelihoodKernel::batch) {
    columns_.set(slot, episodes_[std::size_t(slot)]);
    rows_.set(slot, *policies_[std::size_t(slot)].batch);  // and its block's phases
    const int m = episodes_[std::size_t(slot)].length();
    if (m > rows_.phaseSteps()) rows_.setPhaseSteps(m);  // every block's, when episodes grow
  }
  returns_(slot) = episodes_[std::size_t(slot)].meanReward();
  // column: every other episode under the new policy
  const Eigen::VectorXd computed =
      column ? Eigen::VectorXd() : logLikelihoodsUnder(policies_[std::size_t(slot)]);
  const Eigen::VectorXd& col = column ? *column : computed;
  for (int i = 0; i < old_n; ++i) {
    if (i == slot) continue;
    const double old_value = grow ? kNegInf : store_(i, slot);
    const double new_value = col(i);
    store_(i, slot) = new_value;
    updateRowEntry(i, old_value, new_value);
  }
  // row: the new episode under every policy (itself included)
  if (kernel_ == LikelihoodKernel::batch) {
    store_.row(slot).head(size()) =
        batchLogLikelihoods(rows_, episodes_[std::size_t(slot)]).transpose();
  } else {
    std::vector<const KernelPolicy*> all;
    for (const KernelPolicy& p : policies_) all.push_back(&p);
    store_.row(slot).head(size()) = logLikelihoodsOf(all, episodes_[std::size_t(slot)]).transpose();
  }
  resumRow(slot);
}

double LikelihoodCache::logMixture(int i) const {
  if (row_sum_(i) <= 0.0) return kNegInf;
  return row_ref_(i) + std::log(row_sum_(i));
}

Eigen::VectorXd LikelihoodCache::logMixtures() const {
  Eigen::VectorXd out(size());
  for (int i = 0; i < size(); ++i) out(i) = logMixture(i);
  return out;
}

Eigen::VectorXd LikelihoodCache::logLikelihoodsUnder(const Eigen::VectorXd& theta) const {
  return logLikelihoodsUnder(prepare(theta));
}

Estimate LikelihoodCache::shelton(const Eigen::VectorXd& theta) const {
  return sheltonIs(logLikelihoodsUnder(theta), logMixtures(), returns_);
}

Estimate LikelihoodCache::sheltonMember(int j) const {
  return sheltonIs(logLikelihoods().col(j), logMixtures(), returns_);
}

LikelihoodCache::State LikelihoodCache::state() const {
  State s{{}, episodes_, logLikelihoods(), row_ref_, row_sum_, row_peak_, row_updates_};
  for (const auto& p : policies_) s.thetas.push_back(p.policy->parameters());
  return s;
}

void LikelihoodCache::restore(State s) {
  const std::size_t n = s.thetas.size();
  const auto ni = Eigen::Index(n);
  if (s.episodes.size() != n || s.log_lik.rows() != ni || s.log_lik.cols() != ni ||
      s.row_ref.size() != ni || s.row_sum.size() != ni || s.row_peak.size() != ni ||
      s.row_updates.size() != n)
    throw std::invalid_argument("LikelihoodCache::restore: inconsistent sizes");
  std::vector<KernelPolicy> policies;
  for (auto& t : s.thetas) policies.push_back(prepare(t));  // validates sizes
  for (const core::Episode& h : s.episodes)
    if (h.observations.rows() != shape_.observation_size || h.actions.rows() != shape_.action_size ||
        h.observations.cols() < h.length() || h.actions.cols() < h.length())
      throw std::invalid_argument("LikelihoodCache::restore: an episode of the wrong shape");
  policies_ = std::move(policies);
  episodes_ = std::move(s.episodes);
  setEpisodes();
  if (store_.rows() < ni) store_.resize(ni, ni);
  row_ref_ = std::move(s.row_ref);
  row_sum_ = std::move(s.row_sum);
  row_peak_ = std::move(s.row_peak);
  row_updates_ = std::move(s.row_updates);
  lik() = s.log_lik;
  returns_.resize(ni);
  for (std::size_t i = 0; i < n; ++i) returns_(Eigen::Index(i)) = episodes_[i].meanReward();
}

}  // namespace crawler::is
