# app_tests.mk: the robot-side application tests link the application library and, for the
# end-to-end loop tests, the bench's emulated devices (tools/vcan_bench).
TEST_DEPS_test_firmware_app += $(BUILD)/lib/libvcan_bench.a $(BUILD)/lib/libfw_app.a
# fw-robot's command line and exit statuses (host: the test probes the kernel for AF_CAN).
SCRIPT_TESTS += tests/firmware/app/fw_robot_cli_test.sh
TEST_SCRIPT_DEPS += $(FW_ROBOT_BIN)
