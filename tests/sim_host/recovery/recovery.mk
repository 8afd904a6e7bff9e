# recovery.mk: recovery steps while standing run the ODE simulation, so they are host only.
HOST_ONLY_TESTS += test_sim_host_recovery
TEST_DEPS_test_sim_host_recovery += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_recovery += $(SIM_LIBS)
