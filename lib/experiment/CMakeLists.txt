find_package(TBB REQUIRED)
find_package(nlohmann_json REQUIRED)
# crawler_experiment: methods x trials in parallel (TBB), aggregation, summary, gnuplot figures.
add_library(crawler_experiment experiment.cpp config.cpp plot.cpp)
target_include_directories(crawler_experiment PUBLIC ${CRAWLER_INCLUDE_DIR})
target_link_libraries(crawler_experiment PUBLIC crawler_learn crawler_env nlohmann_json::nlohmann_json
                                         PRIVATE TBB::tbb crawler_core)
crawler_warnings(crawler_experiment)
