// ArchiveValuation (declared in mgg_ga.hpp): GA-IS valued over an experience archive.
#include <cmath>
#include <stdexcept>

#include "crawler/learn/methods/mgg_ga.hpp"

namespace crawler::learn {

ArchiveValuation::ArchiveValuation(policy::PolicyShape shape, int capacity, double ess_guard,
                                   double ess_target, bool confirm, double recommend_ess)
    : shape_(shape),
      capacity_(capacity),
      ess_guard_(ess_guard),
      ess_target_(ess_target),
      confirm_(confirm),
      recommend_ess_(recommend_ess),
      archive_(shape, capacity, is::LikelihoodKernel::batch) {
  if (capacity < 1) throw std::invalid_argument("ArchiveValuation: capacity must be >= 1");
}

void ArchiveValuation::initialise(std::vector<Eigen::VectorXd> members,
                                  std::vector<core::Episode> episodes) {
  if (int(members.size()) > capacity_)
    throw std::invalid_argument("ArchiveValuation: the archive (" + std::to_string(capacity_) +
                                " episodes) must hold the initial population (" +
                                std::to_string(members.size()) + ")");
  members_.clear();
  for (const Eigen::VectorXd& t : members) members_.push_back(archive_.prepare(t));
  archive_.reset(std::move(members), std::move(episodes));
  oldest_ = 0;
  const int n = archive_.size();
  member_lik_.resize(capacity_, n);
  member_lik_.topRows(n) = archive_.logLikelihoods();  // member j ran episode j
}

const Eigen::VectorXd& ArchiveValuation::member(int j) const {
  return members_.at(std::size_t(j)).policy->parameters();
}

Eigen::VectorXd ArchiveValuation::memberLogLikelihoods(int j) const {
  return member_lik_.col(j).head(archive_.size());
}

is::Estimate ArchiveValuation::valueOfColumn(const Eigen::VectorXd& log_target,
                                             const Eigen::VectorXd& log_mixture) const {
  return is::sheltonIs(log_target, log_mixture, archive_.returns(), ess_target_);
}

std::vector<is::Estimate> ArchiveValuation::memberEstimates() const {
  return memberValues(ess_target_);
}

std::vector<is::Estimate> ArchiveValuation::memberValues(double ess_target) const {
  std::vector<is::Estimate> out;
  if (archive_.size() == 0) return out;
  const Eigen::VectorXd mix = archive_.logMixtures();
  for (int j = 0; j < size(); ++j)
    out.push_back(is::sheltonIs(memberLogLikelihoods(j), mix, archive_.returns(), ess_target));
  return out;
}

std::vector<is::Estimate> ArchiveValuation::valueFamily(
    const std::array<int, 2>& parents, const std::vector<Eigen::VectorXd>& children,
    const std::vector<core::Episode>*) const {
  const Eigen::VectorXd mix = archive_.logMixtures();
  std::vector<is::Estimate> out;
  for (int p : parents) out.push_back(valueOfColumn(memberLogLikelihoods(p), mix));
  valued_.clear();
  changed_.clear();
  for (const Eigen::VectorXd& c : children) {
    valued_.emplace_back(c, archive_.logLikelihoodsUnder(archive_.prepare(c)));
    out.push_back(valueOfColumn(valued_.back().second, mix));
  }
  return out;
}

int ArchiveValuation::addEpisode(const Eigen::VectorXd& theta, core::Episode episode,
                                 const Eigen::VectorXd& column) {
  int slot;
  if (archive_.size() < capacity_) {
    slot = archive_.size();
    archive_.append(theta, std::move(episode), column);
  } else {
    slot = oldest_;
    archive_.replace(slot, theta, std::move(episode), column);
    oldest_ = (oldest_ + 1) % capacity_;
  }
  std::vector<const is::KernelPolicy*> members;
  for (const is::KernelPolicy& m : members_) members.push_back(&m);
  member_lik_.row(slot).head(size()) =
      archive_.logLikelihoodsOf(members, archive_.episode(slot)).transpose();
  changed_.push_back(slot);
  return slot;
}

void ArchiveValuation::replace(int slot, Eigen::VectorXd theta, const is::Estimate&,
                               core::Episode* fresh_episode) {
  if (slot < 0 || slot >= size()) throw std::out_of_range("ArchiveValuation::replace: bad slot");
  const int n = archive_.size();
  Eigen::VectorXd column;
  is::KernelPolicy prepared;
  const bool stays = members_[std::size_t(slot)].policy->parameters() == theta;
  if (stays) {
    column = member_lik_.col(slot).head(n);  // a parent that stays: its column is current
    prepared = members_[std::size_t(slot)];
  } else {
    prepared = archive_.prepare(theta);
    for (const auto& [child, child_column] : valued_) {
      if (child.size() != theta.size() || child != theta) continue;
      column = child_column;
      column.conservativeResize(n);  // the archive may have grown since
      for (int i : changed_) column(i) = archive_.logLikelihood(prepared, archive_.episode(i));
      break;
    }
    if (column.size() == 0) column = archive_.logLikelihoodsUnder(prepared);
  }
  if (!confirm_ || stays) {
    member_lik_.col(slot).head(n) = column;
    members_[std::size_t(slot)] = std::move(prepared);
    addEpisode(theta, std::move(*fresh_episode), column);
    return;
  }
  // Confirm: the episode is data whoever keeps the slot; theta, its behaviour policy, now has
  // the archive's column of that slot (every episode's likelihood under theta).
  const int added = addEpisode(theta, std::move(*fresh_episode), column);
  const Eigen::VectorXd mix = archive_.logMixtures();
  const Eigen::VectorXd grown = archive_.logLikelihoods().col(added);
  const is::Estimate candidate = valueOfColumn(grown, mix);
  const is::Estimate incumbent = valueOfColumn(memberLogLikelihoods(slot), mix);
  if (candidate.value >= incumbent.value || std::isnan(incumbent.value)) {
    member_lik_.col(slot).head(archive_.size()) = grown;
    members_[std::size_t(slot)] = std::move(prepared);
  } else {
    ++rejected_;
  }
}

std::pair<int, double> ArchiveValuation::best() const {
  return firstOfHighest(memberValues(recommend_ess_ > 0.0 ? recommend_ess_ : ess_target_));
}

is::Estimate ArchiveValuation::estimate(const Eigen::VectorXd& theta) const {
  if (archive_.size() == 0) return is::Estimate{};
  return valueOfColumn(archive_.logLikelihoodsUnder(theta), archive_.logMixtures());
}

void ArchiveValuation::save(core::BinaryWriter& w) const {
  w.u64(members_.size());
  for (const auto& m : members_) w.vec(m.policy->parameters());
  writeCache(w, archive_);
  w.u64(std::uint64_t(oldest_));
  w.mat(member_lik_.topRows(archive_.size()));
}

void ArchiveValuation::load(core::BinaryReader& r, int population, Eigen::Index parameters) {
  const std::uint64_t n = r.u64();
  if (n != 0 && n != std::uint64_t(population)) r.fail("population size differs from config");
  std::vector<is::KernelPolicy> members;
  for (std::uint64_t j = 0; j < n; ++j) {
    Eigen::VectorXd t = r.vec();
    if (t.size() != parameters) r.fail("parameter vector of the wrong size");
    try {
      members.push_back(archive_.prepare(t));
    } catch (const std::invalid_argument& e) {
      r.fail(e.what());
    }
  }
  is::LikelihoodCache::State s = readCache(r, std::uint64_t(capacity_), parameters);
  const std::uint64_t k = s.thetas.size();
  if ((k == 0) != (n == 0)) r.fail("archive and population disagree");
  const std::uint64_t oldest = r.u64();
  if (oldest >= std::uint64_t(capacity_) || (oldest != 0 && k < std::uint64_t(capacity_)))
    r.fail("archive ring position out of range");
  Eigen::MatrixXd lik = r.mat();
  if (lik.rows() != Eigen::Index(k) || lik.cols() != Eigen::Index(n))
    r.fail("member likelihoods of the wrong size");
  try {
    archive_.restore(std::move(s));
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  members_ = std::move(members);
  oldest_ = int(oldest);
  member_lik_.resize(capacity_, Eigen::Index(n));
  member_lik_.topRows(Eigen::Index(k)) = lik;
}

}  // namespace crawler::learn
