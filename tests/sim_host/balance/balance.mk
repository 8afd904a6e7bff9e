# balance.mk: the whole-body balance scenarios run the ODE simulation, so they are host only.
HOST_ONLY_TESTS += test_sim_host_balance
TEST_DEPS_test_sim_host_balance += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_balance += $(SIM_LIBS)
