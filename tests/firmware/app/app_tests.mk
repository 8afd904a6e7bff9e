# app_tests.mk: the robot-side application tests link the application library and, for the
# end-to-end loop tests, the bench's emulated devices (tools/vcan_bench).
TEST_DEPS_test_firmware_app += $(BUILD)/lib/libvcan_bench.a $(BUILD)/lib/libfw_app.a
