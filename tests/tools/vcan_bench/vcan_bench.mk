# vcan_bench.mk (tests): the bench tools' unit tests, and the whole bench as a script test (host
# only: it boots the user-mode Linux kernel; see tools/vcan_bench/vcan_bench.mk).
TEST_DEPS_test_tools_vcan_bench += $(BUILD)/lib/libvcan_bench.a $(BUILD)/lib/libfw_app.a
SCRIPT_TESTS += tests/tools/vcan_bench/vcan_bench_test.sh
