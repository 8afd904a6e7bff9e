# operator.mk: the operator channel against the simulated robot (ODE: host only).
HOST_ONLY_TESTS += test_sim_host_operator
TEST_DEPS_test_sim_host_operator += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_operator += $(SIM_LIBS)
