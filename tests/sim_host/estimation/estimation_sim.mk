# estimation_sim.mk: the estimator against the ODE ground truth needs the simulation (host only).
# The harness (estimator_accuracy.cc) is archived, because test dependencies are linked as given.
HOST_ONLY_TESTS += test_sim_host_estimation
EST_SIM_SUPPORT_LIB := $(BUILD)/lib/libest_sim_support.a
$(EST_SIM_SUPPORT_LIB): $(call obj_of,tests/sim_host/estimation/estimator_accuracy.cc)
TEST_DEPS_test_sim_host_estimation += $(EST_SIM_SUPPORT_LIB) $(LIB_SIM_HOST) $(LIB_FW_APP)
TEST_LIBS_test_sim_host_estimation += $(SIM_LIBS)
