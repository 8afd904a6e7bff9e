# qpsolve.mk: the host tool that reads a QPS file and solves it with the firmware QP solver.
# The reader and the KKT residuals (qp_kkt.cc) are an archive so tests can list it in TEST_DEPS
# (the test link rule names TEST_DEPS both as prerequisites and explicitly; an object there would
# be linked twice).
QPSOLVE := $(BUILD)/bin/qpsolve
LIB_QPS := $(BUILD)/lib/libqps.a
$(LIB_QPS): $(BUILD)/obj/tools/qpsolve/qps_reader.o $(BUILD)/obj/tools/qpsolve/qp_kkt.o
$(eval $(call program,$(QPSOLVE),$(BUILD)/obj/tools/qpsolve/qpsolve_main.o $(LIB_QPS) $(STACK_LIBS)))
$(call obj_of,tools/qpsolve/qpsolve_main.cc): | $(CLI11_LINK)
