# oracle.mk: the cvxopt oracle test (host only: needs Debian's python3-cvxopt). Its data file is
# made once per build folder from make_oracle.py (about 30 s) and remade when the script changes.
HOST_ONLY_TESTS += test_firmware_qp_oracle
QP_ORACLE_DATA := $(HOST_BUILD)/qp_oracle/random_qps.bin
$(QP_ORACLE_DATA): tests/firmware/qp/oracle/make_oracle.py | $(SETUP_STAMP)
	$(call msg,PYTHON,$@)
	$(Q)mkdir -p $(@D) && $(PYTHON) $< $@.tmp >$@.log && mv $@.tmp $@
ifneq ($(IS_HOST),)
TEST_SCRIPT_DEPS += $(QP_ORACLE_DATA)
endif
TEST_DEPS_test_firmware_qp_oracle += $(BUILD)/lib/libqps.a
