# safety.mk: the closed-loop safety tests run the ODE simulation, so they are host only.
HOST_ONLY_TESTS += test_sim_host_safety
TEST_DEPS_test_sim_host_safety += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_safety += $(SIM_LIBS)
