crawler_test(crawler_env_test SOURCES crawler_env_test.cpp LIBS crawler_env)
crawler_test(keyframe_gait_test SOURCES keyframe_gait_test.cpp LIBS crawler_env_core)
crawler_test(blowup_test SOURCES blowup_test.cpp LIBS crawler_env)
crawler_test(episode_test SOURCES episode_test.cpp LIBS crawler_env_core)
