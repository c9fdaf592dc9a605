# crawler_policy: the paper's Gaussian policy (4.2), its truncated-normal density and gradient.
crawler_add_library(policy truncated_normal.cpp gaussian_policy.cpp)
target_link_libraries(crawler_policy PUBLIC crawler_core Eigen3::Eigen)
