# The experiment module: aggregation and thresholds as arithmetic, config files, the shipped
# presets, and the quick preset end to end (integration).
crawler_test(experiment_test SOURCES experiment_test.cpp LIBS crawler_experiment)
# experiments over several robots: the "robots" config, the robots preset, the comparison
crawler_test(suite_test SOURCES suite_test.cpp LIBS crawler_experiment)
