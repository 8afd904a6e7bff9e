# app.mk: fw-robot, the robot-side main (firmware/app/fw_robot_main.cc), for every toolchain; it
# links no ODE. The other application objects form libfw_app.a for the tests and the bench tools.
LIB_FW_APP := $(BUILD)/lib/libfw_app.a
FW_APP_LIB_OBJS := $(filter-out %_main.o,$(FIRMWARE_APP_OBJS))
$(LIB_FW_APP): $(FW_APP_LIB_OBJS)
FW_ROBOT_BIN := $(BUILD)/bin/fw-robot
$(eval $(call program,$(FW_ROBOT_BIN),$(BUILD)/obj/firmware/app/fw_robot_main.o $(LIB_FW_APP) $(STACK_LIBS)))
