# sim_rtf.mk: the simulation real-time-factor benchmark links the ODE plant.
BENCH_DEPS_sim_rtf := $(LIB_SIM_HOST) $(LIB_FW_APP)
BENCH_LIBS_sim_rtf := $(SIM_LIBS)
