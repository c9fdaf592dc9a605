add_library(crawler_sim world.cpp)
target_include_directories(crawler_sim PUBLIC ${CRAWLER_INCLUDE_DIR})
# Bullet stays PRIVATE: nothing above sim sees a Bullet header or its precision flag.
target_link_libraries(crawler_sim PUBLIC crawler_robot Eigen3::Eigen PRIVATE PkgConfig::BULLET)
crawler_warnings(crawler_sim)
