# crawler_is_bench: cached likelihood matrix vs full recomputation (issue 3 benchmark).
crawler_bench(crawler_is_bench SOURCES is_bench.cpp LIBS crawler_is)
