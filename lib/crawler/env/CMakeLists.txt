# crawler_env_core: the Env interface, the one episode loop (episode.hpp) and the keyframe gait:
# all that learning code may see.
crawler_add_library(env_core env.cpp episode.cpp keyframe_gait.cpp toy_env.cpp)
target_link_libraries(crawler_env_core PUBLIC crawler_core Eigen3::Eigen)

# crawler_env: CrawlerEnv, the Bullet crawler behind the Env interface.
if(CRAWLER_BUILD_SIM)
  crawler_add_library(env crawler_env.cpp capture.cpp)
  target_link_libraries(crawler_env PUBLIC crawler_env_core crawler_robot PRIVATE crawler_sim)
endif()
