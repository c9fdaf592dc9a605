# crawler_learn: learners (GA-IS, naive GA, SGA) on one interface, rollouts, checkpoints,
# learning-curve output. Sees environments only through env::Env.
crawler_add_library(learn checkpoint.cpp rollout.cpp learner.cpp ga_is.cpp naive_ga.cpp sga.cpp
                          curve.cpp search.cpp)
target_link_libraries(crawler_learn PUBLIC crawler_ga crawler_is crawler_policy crawler_env_core
                                           Eigen3::Eigen crawler_core)
