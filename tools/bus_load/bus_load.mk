# bus_load.mk: the bus-load tool (build/<toolchain>/bin/bus_load) and its script test.
BUS_LOAD_BIN := $(BUILD)/bin/bus_load
$(eval $(call program,$(BUS_LOAD_BIN),$(BUILD)/obj/tools/bus_load/bus_load_main.o $(STACK_LIBS)))
SCRIPT_TESTS += tests/tools/bus_load_test.sh
$(call obj_of,tools/bus_load/bus_load_main.cc): | $(CLI11_LINK)
