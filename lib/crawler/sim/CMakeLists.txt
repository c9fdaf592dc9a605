crawler_add_library(sim world.cpp)
# Bullet stays PRIVATE: nothing above sim sees a Bullet header or its precision flag.
target_link_libraries(crawler_sim PUBLIC crawler_robot Eigen3::Eigen PRIVATE PkgConfig::BULLET)
