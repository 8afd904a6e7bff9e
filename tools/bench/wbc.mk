# wbc.mk: the whole-body controller benchmark runs the controller in the closed loop of the ODE
# simulation (realistic states and active sets), so it links the plant.
BENCH_DEPS_wbc := $(LIB_SIM_HOST) $(LIB_FW_APP)
BENCH_LIBS_wbc := $(SIM_LIBS)
