#include "crawler/learn/fault_rule.hpp"

#include "crawler/learn/learner.hpp"

namespace crawler::learn {

bool mostFaulted(std::uint64_t faulted, std::uint64_t episodes) {
  return episodes > 0 && 2 * faulted > episodes;
}

bool learnerMostFaulted(const Learner& learner) {
  return learner.episodes() >= kFaultRuleMinEpisodes &&
         mostFaulted(learner.faultedEpisodes(), learner.episodes());
}

std::string faultMessage(const std::string& urdf, std::uint64_t faulted, std::uint64_t episodes,
                         const std::string& what, const std::string& last_fault) {
  return urdf + ": the physics blew up in " + std::to_string(faulted) + " of " +
         std::to_string(episodes) + " " + what + " (" +
         (last_fault.empty() ? std::string("non-finite or runaway state") : "last: " + last_fault) +
         "; a faulted episode is worth 0): check the URDF's masses, inertias, limits and efforts";
}

}  // namespace crawler::learn
