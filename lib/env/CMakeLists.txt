# crawler_env_core: the Env interface and Episode record, all that learning code may see.
add_library(crawler_env_core env.cpp keyframe_gait.cpp toy_env.cpp)
target_include_directories(crawler_env_core PUBLIC ${CRAWLER_INCLUDE_DIR})
target_link_libraries(crawler_env_core PUBLIC Eigen3::Eigen PRIVATE crawler_core)
crawler_warnings(crawler_env_core)

# crawler_env: CrawlerEnv, the Bullet crawler behind the Env interface.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/crawler_env.cpp)
  add_library(crawler_env crawler_env.cpp)
  target_link_libraries(crawler_env PUBLIC crawler_env_core crawler_robot PRIVATE crawler_sim)
  crawler_warnings(crawler_env)
endif()
