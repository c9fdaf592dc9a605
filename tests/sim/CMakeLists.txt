crawler_test(world_test SOURCES world_test.cpp LIBS crawler_sim)
crawler_test(published_robot_test SOURCES published_robot_test.cpp LIBS crawler_sim crawler_env)
