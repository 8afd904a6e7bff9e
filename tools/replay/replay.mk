# replay.mk: fw-replay (tools/replay/), the deterministic replay runner, for every toolchain (it
# needs no ODE: the controller alone over a tick recording, through firmware/app/replay_loop.h).
REPLAY_BIN := $(BUILD)/bin/fw-replay
REPLAY_LIB_OBJS := $(call obj_of,tools/replay/stream_compare.cc)
LIB_REPLAY := $(BUILD)/lib/libreplay.a
$(LIB_REPLAY): $(REPLAY_LIB_OBJS)
$(eval $(call program,$(REPLAY_BIN),$(BUILD)/obj/tools/replay/replay_main.o $(LIB_REPLAY) $(LIB_FW_APP) $(STACK_LIBS)))
$(call obj_of,tools/replay/replay_main.cc): | $(CLI11_LINK)
