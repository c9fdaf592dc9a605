# crawler_learn: the learner driver (budget, evaluation, records, checkpoints) and the learning
# methods on one ask/tell interface, rollouts, learning-curve output. Sees environments only
# through env::Env. A method is one file in methods/ and one line in methods/method_list.inc.
file(GLOB crawler_method_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/methods/*.cpp)
crawler_add_library(learn checkpoint.cpp rollout.cpp env_pool.cpp method.cpp learner.cpp fault_rule.cpp
                          curve.cpp search.cpp ${crawler_method_sources})
# TBB (which pagmo needs anyway): the episodes of a generation at once (env_pool.cpp)
target_link_libraries(crawler_learn PUBLIC crawler_ga crawler_is crawler_policy crawler_env_core
                                           Eigen3::Eigen crawler_core PRIVATE crawler_peers TBB::tbb)
