# ld.mk: link-time policy. The forbidden-symbol check runs as part of every build (`all`).
FORBIDDEN_OK := $(BUILD)/checks/forbidden-symbols.ok
$(FORBIDDEN_OK): $(EMBEDDED_OBJS) ld/forbidden_symbols.txt tools/checks/forbidden_symbols.sh
	$(call msg,CHECK,forbidden symbols ($(words $(EMBEDDED_OBJS)) objects))
	$(Q)mkdir -p $(@D)
	$(Q)printf '%s\n' $(EMBEDDED_OBJS) > $(BUILD)/checks/embedded-objects.txt
	$(Q)LD=$(LD) NM=$(NM) tools/checks/forbidden_symbols.sh ld/forbidden_symbols.txt \
	  $(BUILD)/checks/embedded-partial.o $(EMBEDDED_OBJS) >/dev/null
	$(Q)touch $@
CHECKS += $(FORBIDDEN_OK)

# The controller's static state section (ld/fw_state.ld, INSERT after .bss, size-checked against
# ld/fw_state_budget.ld). fw-robot is linked with it; the path is literal because app.mk, which
# names FW_ROBOT_BIN, is included after this fragment.
FW_STATE_LD := ld/fw_state.ld
FW_STATE_LD_DEPS := ld/fw_state.ld ld/fw_state_budget.ld
FW_STATE_LDFLAGS := -Wl,-T,$(FW_STATE_LD)
$(BUILD)/bin/fw-robot: LDFLAGS += $(FW_STATE_LDFLAGS)
$(BUILD)/bin/fw-robot: $(FW_STATE_LD_DEPS)
