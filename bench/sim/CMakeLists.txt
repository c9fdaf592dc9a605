crawler_bench(env_bench SOURCES env_bench.cpp LIBS crawler_env crawler_sim)
