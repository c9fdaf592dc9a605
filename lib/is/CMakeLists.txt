# crawler_is: importance-sampling estimators in log space, the population likelihood cache and
# its per-decision counterpart.
add_library(crawler_is estimators.cpp likelihood_cache.cpp per_decision.cpp)
target_include_directories(crawler_is PUBLIC ${CRAWLER_INCLUDE_DIR})
target_link_libraries(crawler_is PUBLIC crawler_policy crawler_env_core Eigen3::Eigen)
crawler_warnings(crawler_is)
