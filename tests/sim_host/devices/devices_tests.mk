# devices_tests.mk: the simulated-device library's tests; no ODE, so they also run cross-built.
TEST_DEPS_test_sim_host_devices += $(LIB_SIM_DEVICES)
