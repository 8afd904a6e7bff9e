# delay_comp.mk: fixed-delay compensation (thesis 6.2.4) on the simulated robot: the ODE simulation, so host only.
HOST_ONLY_TESTS += test_sim_host_delay_comp
TEST_DEPS_test_sim_host_delay_comp += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_delay_comp += $(SIM_LIBS)
