# socketcan.mk: the SocketCAN back end's tests link the in-memory fake kernel (test support).
LIB_FAKE_CAN_KERNEL := $(BUILD)/lib/libtest_fake_can_kernel.a
$(LIB_FAKE_CAN_KERNEL): $(call obj_of,tests/hal/socketcan/fake_can_kernel.cc)
TEST_DEPS_test_hal_socketcan += $(LIB_FAKE_CAN_KERNEL)
