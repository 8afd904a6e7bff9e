# sim_host_tests.mk: the simulation tests need ODE and urdfdom, so they run on the host only.
HOST_ONLY_TESTS += test_sim_host
TEST_DEPS_test_sim_host += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host += $(SIM_LIBS)
