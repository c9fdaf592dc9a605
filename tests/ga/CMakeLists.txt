crawler_test(ga_undx_test SOURCES undx_test.cpp LIBS crawler_ga)
crawler_test(ga_mgg_test SOURCES mgg_test.cpp LIBS crawler_ga)
