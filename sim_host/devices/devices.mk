# devices.mk: the simulated-device library (ODE-free) as its own archive, for the programs and
# tests that use it without the simulation: the vcan bench emulator, the driver test fakes. The
# simulation gets the same objects through libsim_host.a (they live under sim_host/).
SIM_DEVICES_OBJS := $(call obj_of,$(call find_cc,sim_host/devices))
LIB_SIM_DEVICES := $(BUILD)/lib/libsim_devices.a
$(LIB_SIM_DEVICES): $(SIM_DEVICES_OBJS)
