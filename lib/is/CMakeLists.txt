# crawler_is: importance-sampling estimators in log space and the population likelihood cache.
add_library(crawler_is estimators.cpp likelihood_cache.cpp)
target_include_directories(crawler_is PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(crawler_is PUBLIC crawler_policy crawler_env_core Eigen3::Eigen)
crawler_warnings(crawler_is)
