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
