# crawler_policy: the Policy and PolicyClass interfaces; the paper's sigmoid-Gaussian policy (4.2), its
# truncated-normal density and gradient.
crawler_add_library(policy policy.cpp truncated_normal.cpp sigmoid_gaussian.cpp
                            periodic_gaussian.cpp)
target_link_libraries(crawler_policy PUBLIC crawler_core Eigen3::Eigen)
