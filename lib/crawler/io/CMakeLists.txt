find_package(nlohmann_json REQUIRED)
# crawler_io: the policy file (policy.json) that `crawler train` writes and `eval`, `render` and
# the Python module read, learner configurations as JSON, atomic text writes, and a training run
# as a folder (training_run.hpp: checkpoint, curve and policy file, resume checks, stops).
crawler_add_library(io policy_file.cpp settings_json.cpp training_run.cpp)
target_link_libraries(crawler_io PUBLIC crawler_learn crawler_policy crawler_robot Eigen3::Eigen
                                 nlohmann_json::nlohmann_json PRIVATE crawler_core)
