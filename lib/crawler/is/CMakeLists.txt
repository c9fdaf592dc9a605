# crawler_is: importance-sampling estimators in log space, the population likelihood cache and
# its per-decision counterpart.
crawler_add_library(is estimators.cpp likelihood_cache.cpp per_decision.cpp)
target_link_libraries(crawler_is PUBLIC crawler_policy crawler_env_core Eigen3::Eigen)
