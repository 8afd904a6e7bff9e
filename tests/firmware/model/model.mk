# model.mk (tests): the two robots the dynamics tests compile side by side, whatever ROBOT= is.
#   gen/test_models/atlas_v5_model.h  fw::robot::test_atlas_v5  (firmware/robot/atlas_v5.urdf)
#   gen/test_models/h2_model.h        fw::robot::test_h2        (tests/firmware/model/data/h2.urdf)
TEST_MODEL_DIR := $(BUILD)/gen/test_models
TEST_MODEL_HEADERS := $(TEST_MODEL_DIR)/atlas_v5_model.h $(TEST_MODEL_DIR)/h2_model.h
$(TEST_MODEL_DIR)/atlas_v5_model.h: firmware/robot/atlas_v5.urdf $(MODEL_GEN)
	$(call msg,GEN,$@)
	$(Q)mkdir -p $(@D) && $(MODEL_GEN) --urdf $< --out $@ --namespace test_atlas_v5 && touch $@
$(TEST_MODEL_DIR)/h2_model.h: tests/firmware/model/data/h2.urdf $(MODEL_GEN)
	$(call msg,GEN,$@)
	$(Q)mkdir -p $(@D) && $(MODEL_GEN) --urdf $< --out $@ --namespace test_h2 && touch $@
$(call obj_of,$(call find_cc,tests/firmware/model tools/bench)): | $(TEST_MODEL_HEADERS)

# The MuJoCo oracle runs on the host only (Debian's libmujoco is x86-64 here).
TEST_LIBS_test_firmware_model_mujoco += -lmujoco -lurdfdom_model
HOST_ONLY_TESTS += test_firmware_model_mujoco

# The test robots' dynamics, compiled once for both test binaries (test_robots.h declares them
# extern); an archive, so that the link takes it only where it is used.
LIB_TEST_ROBOT_DYNAMICS := $(BUILD)/lib/libtest_robot_dynamics.a
$(LIB_TEST_ROBOT_DYNAMICS): $(call obj_of,tests/firmware/model/test_robot_dynamics.cc)
TEST_DEPS_test_firmware_model += $(LIB_TEST_ROBOT_DYNAMICS)
TEST_DEPS_test_firmware_model_mujoco += $(LIB_TEST_ROBOT_DYNAMICS)
