#include "crawler/env/env.hpp"

namespace crawler::env {

bool Box::contains(const Eigen::VectorXd& v) const {
  if (v.size() != low.size()) return false;
  return ((v.array() >= low.array()) && (v.array() <= high.array())).all();
}

const char* toString(StepEnd end) {
  switch (end) {
    case StepEnd::Reached: return "reached";
    case StepEnd::TouchChanged: return "touch";
    case StepEnd::Timeout: return "timeout";
    case StepEnd::Fault: return "fault";
    case StepEnd::Fell: return "fell";
  }
  return "?";
}

}  // namespace crawler::env
