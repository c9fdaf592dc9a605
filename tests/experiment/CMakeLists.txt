# The experiment module: aggregation and thresholds as arithmetic, config files, the shipped
# presets, and the quick preset end to end (integration).
crawler_test(experiment_test SOURCES experiment_test.cpp LIBS crawler_experiment)
