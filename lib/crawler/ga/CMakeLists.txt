# crawler_ga: UNDX crossover, MGG generation alternation, linear-ranking roulette.
crawler_add_library(ga undx.cpp mgg.cpp)
target_link_libraries(crawler_ga PUBLIC crawler_core Eigen3::Eigen)
