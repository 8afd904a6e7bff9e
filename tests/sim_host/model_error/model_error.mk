# model_error.mk: the modelling-error scenarios (thesis 6.2.3, Fig. 6.3) run the ODE simulation, so they are host only.
HOST_ONLY_TESTS += test_sim_host_model_error
TEST_DEPS_test_sim_host_model_error += $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_model_error += $(SIM_LIBS)
