# qpsolve.mk: the host tool that reads a QPS file and solves it with the firmware QP solver.
QPSOLVE := $(BUILD)/bin/qpsolve
QPS_READER_OBJS := $(BUILD)/obj/tools/qpsolve/qps_reader.o
$(QPSOLVE): $(BUILD)/obj/tools/qpsolve/qpsolve_main.o $(QPS_READER_OBJS) $(STACK_LIBS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(CXX) $(LDFLAGS) -o $@ $(filter %.o,$^) $(STACK_LIBS)
PROGRAMS += $(QPSOLVE)
