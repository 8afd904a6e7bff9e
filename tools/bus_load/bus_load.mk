# bus_load.mk: the bus-load tool (build/<toolchain>/bin/bus_load) and its script test.
BUS_LOAD_BIN := $(BUILD)/bin/bus_load
$(BUS_LOAD_BIN): $(BUILD)/obj/tools/bus_load/bus_load_main.o $(STACK_LIBS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(CXX) $(LDFLAGS) -o $@ $< $(STACK_LIBS)
PROGRAMS += $(BUS_LOAD_BIN)
SCRIPT_TESTS += tests/tools/bus_load_test.sh
$(call obj_of,tools/bus_load/bus_load_main.cc): | $(CLI11_LINK)
