# The shipped robots (robots/*.urdf) end to end through CrawlerEnv, with their shipped gaits.
crawler_test(robots_test SOURCES robots_test.cpp LIBS crawler_env crawler_learn crawler_render)
