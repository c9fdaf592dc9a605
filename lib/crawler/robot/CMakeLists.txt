crawler_add_library(robot robot_model.cpp plausibility.cpp)
target_include_directories(crawler_robot SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(crawler_robot PUBLIC Eigen3::Eigen PRIVATE crawler_core ${urdfdom_LIBRARIES} tinyxml2::tinyxml2 assimp::assimp)
