# plot.mk: the log plot tool's script test (host: it runs the sim to make a log).
SCRIPT_TESTS += tests/tools/plot_sim_test.sh
SCRIPT_TESTS += tests/tools/plot_walk_test.sh
