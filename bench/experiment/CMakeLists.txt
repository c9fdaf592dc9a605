# crawler_experiment_bench: wall time of the quick preset with 1 and 2 jobs (issue 5 benchmark).
crawler_bench(crawler_experiment_bench SOURCES experiment_bench.cpp LIBS crawler_experiment)
