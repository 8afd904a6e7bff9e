# model_probe.mk: build/host/bin/model-probe, JSON-lines access to the ROBOT= model (host only).
ifneq ($(IS_HOST),)
MODEL_PROBE := $(BUILD)/bin/model-probe
MODEL_PROBE_OBJS := $(call obj_of,$(sort $(wildcard tools/model_probe/*.cc)))
$(eval $(call program,$(MODEL_PROBE),$(MODEL_PROBE_OBJS) $(LIB_FIRMWARE)))
endif
$(call obj_of,tools/model_probe/model_probe_main.cc): | $(CLI11_LINK)
