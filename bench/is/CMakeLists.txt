# crawler_is_bench: cached likelihood matrix vs full recomputation (issue 3 benchmark).
crawler_bench(crawler_is_bench SOURCES is_bench.cpp LIBS crawler_is)
# crawler_is_archive_bench: a GA-IS generation's IS work with an experience archive of K
# episodes, against the same generation's env work (issue 11 benchmark).
if(TARGET crawler_env)
  crawler_bench(crawler_is_archive_bench SOURCES archive_bench.cpp LIBS crawler_learn crawler_env)
endif()
