# crawler_policy: the paper's Gaussian policy (4.2), its truncated-normal density and gradient,
# and stateless random draws shared by the learning modules.
add_library(crawler_policy truncated_normal.cpp gaussian_policy.cpp)
target_include_directories(crawler_policy PUBLIC ${CRAWLER_INCLUDE_DIR})
target_link_libraries(crawler_policy PUBLIC crawler_env_core Eigen3::Eigen)
crawler_warnings(crawler_policy)
