# model_gen.mk (tests): the generator's script test (error messages, reproducibility).
SCRIPT_TESTS += tests/tools/model_gen/model_gen_test.sh
TEST_SCRIPT_DEPS += $(MODEL_GEN) $(ROBOT_HEADER)
