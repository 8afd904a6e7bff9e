# viewer.mk: the replay viewer (tools/viewer/): `make viewer` assembles the page with Debian's
# three.js in build/host/viewer/ (it runs from file:// with no network); its script test.
VIEWER_DIR := $(HOST_BUILD)/viewer
THREE_JS_DIR := /usr/share/javascript/three
VIEWER_FILES := $(VIEWER_DIR)/index.html $(VIEWER_DIR)/viewer.js $(VIEWER_DIR)/three.min.js $(VIEWER_DIR)/OrbitControls.js

$(VIEWER_DIR)/index.html $(VIEWER_DIR)/viewer.js: $(VIEWER_DIR)/%: tools/viewer/%
	$(Q)mkdir -p $(@D) && cp $< $@
$(VIEWER_DIR)/three.min.js: | $(SETUP_STAMP)
	$(Q)mkdir -p $(@D) && cp $(THREE_JS_DIR)/build/three.min.js $@
$(VIEWER_DIR)/OrbitControls.js: | $(SETUP_STAMP)
	$(Q)mkdir -p $(@D) && cp $(THREE_JS_DIR)/examples/js/controls/OrbitControls.js $@

.PHONY: viewer
viewer: $(VIEWER_FILES)
	$(Q)echo "viewer: file://$(abspath $(VIEWER_DIR))/index.html"

ifeq ($(IS_HOST),1)
sim: $(VIEWER_FILES)
SCRIPT_TESTS += tests/tools/viewer_test.sh
TEST_SCRIPT_DEPS += $(VIEWER_FILES)
endif
