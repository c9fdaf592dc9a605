# crawler_train_bench: the README's main training run (GA-IS, 30,000 steps, default crawler) on
# 1 and 2 threads: median wall time, and that the runs are identical (issue 14 benchmark).
crawler_bench(crawler_train_bench SOURCES train_bench.cpp LIBS crawler_learn crawler_env)
