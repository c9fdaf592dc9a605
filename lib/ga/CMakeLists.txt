# crawler_ga: UNDX crossover, MGG generation alternation, linear-ranking roulette.
add_library(crawler_ga undx.cpp mgg.cpp)
target_include_directories(crawler_ga PUBLIC ${CRAWLER_INCLUDE_DIR})
target_link_libraries(crawler_ga PUBLIC crawler_policy Eigen3::Eigen)
crawler_warnings(crawler_ga)
