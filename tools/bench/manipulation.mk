# manipulation.mk: the manipulation controller benchmark runs in the closed loop of the ODE
# simulation, so it links the plant.
BENCH_DEPS_manipulation := $(LIB_SIM_HOST) $(LIB_FW_APP)
BENCH_LIBS_manipulation := $(SIM_LIBS)
