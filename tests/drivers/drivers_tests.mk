# drivers_tests.mk: the driver tests answer their own frames with the simulated-device library
# (tests/drivers/test_devices.h), which builds for every toolchain (it has no ODE).
TEST_DEPS_test_drivers += $(LIB_SIM_DEVICES)
