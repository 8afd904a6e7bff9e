# model_probe.mk (tests): the probe seen from outside (host only, numpy).
SCRIPT_TESTS += tests/tools/model_probe/model_probe_test.py
TEST_SCRIPT_DEPS += $(MODEL_PROBE)
