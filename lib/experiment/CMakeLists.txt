find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
# crawler_experiment: methods x trials in parallel (TBB), aggregation, summary, gnuplot figures.
crawler_add_library(experiment experiment.cpp config.cpp plot.cpp)
target_link_libraries(crawler_experiment PUBLIC crawler_learn crawler_env nlohmann_json::nlohmann_json
                                         PRIVATE TBB::tbb crawler_core)
