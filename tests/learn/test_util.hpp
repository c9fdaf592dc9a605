// Helpers shared by the learn tests.
#pragma once

#include <cstdio>
#include <string>

#include "crawler/learn/learner.hpp"

namespace crawler::learn::testing {

// Small, fast configuration on the toy crawler.
inline LearnerConfig toyConfig(Method m) {
  LearnerConfig c;
  c.method = m;
  c.eval.every = 500;
  c.eval.episodes = 5;
  c.sga.learning_rate = 0.1;  // tuned for the toy tasks (rewards in [0, 1]; the crawler's: 0.01)
  return c;
}

inline std::string tempPath(const std::string& name) {
  return std::string(CRAWLER_BINARY_DIR) + "/learn_test_" + name;
}

}  // namespace crawler::learn::testing
