# conformance.mk: the bus conformance suite links the back ends' test pairs and the fake kernel
# (archives: the test link rule names TEST_DEPS both as prerequisites and as inputs). The fake
# kernel's archive is defined in tests/hal/socketcan/socketcan.mk.
LIB_CONFORMANCE_PAIRS := $(BUILD)/lib/libtest_conformance_pairs.a
$(LIB_CONFORMANCE_PAIRS): $(call obj_of,tests/hal/conformance/bus_pairs.cc)
TEST_DEPS_test_hal_conformance += $(LIB_CONFORMANCE_PAIRS) $(BUILD)/lib/libtest_fake_can_kernel.a
