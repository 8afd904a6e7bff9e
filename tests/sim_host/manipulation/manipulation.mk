# manipulation.mk: the manipulation scenarios run the ODE simulation, so they are host only.
HOST_ONLY_TESTS += test_sim_host_manipulation
TEST_DEPS_test_sim_host_manipulation += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_manipulation += $(SIM_LIBS)
