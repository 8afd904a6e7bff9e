# cli.mk: CLI11 (Debian libcli11-dev, header-only) for the host tools' command lines
# (tools/cli/cli_options.h). A cross compiler does not search the host's /usr/include, and must
# not: it sees only CLI11's folder, linked under $(BUILD)/include. Objects that include CLI11
# name CLI11_LINK as an order-only prerequisite (their fragments: `OBJ: | $(CLI11_LINK)`).
CLI11_INC := $(BUILD)/include
CLI11_LINK := $(CLI11_INC)/CLI/CLI.hpp
CPPFLAGS += -isystem $(CLI11_INC)
$(CLI11_LINK): | $(SETUP_STAMP)
	$(Q)mkdir -p $(CLI11_INC) && ln -sfn /usr/include/CLI $(CLI11_INC)/CLI && test -e $@
