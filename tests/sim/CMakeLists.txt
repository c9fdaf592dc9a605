crawler_test(world_test SOURCES world_test.cpp LIBS crawler_sim)
