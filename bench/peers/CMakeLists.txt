# crawler_peers_bench: the cost per generation of PagmoAskTell's ask + tell (two evolves and the
# copies around them) against one plain pagmo evolve.
crawler_bench(crawler_peers_bench SOURCES peers_bench.cpp LIBS crawler_peers Pagmo::pagmo)
