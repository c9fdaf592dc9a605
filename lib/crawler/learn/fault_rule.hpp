// The fault rule of every command, experiment and the Python module (issue 23): a faulted
// episode (the physics blew up: non-finite or runaway state, env::Env::step's `faulted`) is worth
// 0; a run in which most episodes fault says nothing about the policy, so it stops: `crawler
// train`, `eval` and `gait` with exit 2, an experiment with an error naming the run, Python's
// `train` with crawler.PhysicsFault. The message names the URDF and the last fault.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace crawler::learn {

class Learner;

// A run stopped by the fault rule: bad input (the robot), not a failure of the program (the
// program exits 2, as for any input error). what() is faultMessage's one line.
class PhysicsFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Training stops at the first check with at least this many episodes run and most faulted.
inline constexpr std::uint64_t kFaultRuleMinEpisodes = 10;

// More than half of `episodes` faulted (and at least one ran).
bool mostFaulted(std::uint64_t faulted, std::uint64_t episodes);
// The learner's own episodes so far: at least kFaultRuleMinEpisodes, most faulted.
bool learnerMostFaulted(const Learner& learner);

// "URDF: the physics blew up in F of N WHAT (last: FAULT; a faulted episode is worth 0): check
// the URDF's masses, inertias, limits and efforts". `what` says which episodes ("training
// episodes").
std::string faultMessage(const std::string& urdf, std::uint64_t faulted, std::uint64_t episodes,
                         const std::string& what, const std::string& last_fault = "");

}  // namespace crawler::learn
