# teleop.mk: fw-teleop (tools/teleop/), the operator's host tool over the operator channel.
TELEOP_BIN := $(BUILD)/bin/fw-teleop
LIB_TELEOP := $(BUILD)/lib/libteleop.a
$(LIB_TELEOP): $(call obj_of,tools/teleop/teleop_command.cc)
$(eval $(call program,$(TELEOP_BIN),$(BUILD)/obj/tools/teleop/teleop_main.o $(LIB_TELEOP) $(LIB_FW_APP) $(STACK_LIBS)))
$(call obj_of,tools/teleop/teleop_main.cc): | $(CLI11_LINK)
