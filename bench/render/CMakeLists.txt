crawler_bench(render_bench SOURCES render_bench.cpp LIBS crawler_render)
