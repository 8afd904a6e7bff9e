# Makefile: the one non-recursive build of firmware, HAL, drivers, simulation, tests and tools.
#
#   make                      build everything for the host into build/host
#   make CROSS=aarch64-linux-gnu-   build for the onboard computer into build/aarch64-linux-gnu
#   make test | bench | setup | clean       V=1 shows the commands, JOBS=N sets parallelism
#
# Folder fragments (`*.mk` anywhere under the source folders) add their own rules; they may use
# the variables and macros defined here. Every object depends order-only on the setup stamp, so a
# fresh machine installs its Debian packages (tools/setup/setup.sh) before the first compile.

.DEFAULT_GOAL := all
.SUFFIXES:
.DELETE_ON_ERROR:
.SECONDEXPANSION:
.SECONDARY:
SHELL := /bin/bash
# Parallel by default (one job per core); `make JOBS=1` builds serially.
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
MAKEFLAGS += -j$(JOBS) --no-print-directory

# ---- toolchain -------------------------------------------------------------------------------
CROSS ?=
V ?= 0
ifeq ($(CROSS),)
  TRIPLE := host
  RUNNER :=
else
  TRIPLE := $(patsubst %-,%,$(CROSS))
  RUNNER := qemu-$(firstword $(subst -, ,$(TRIPLE)))-static -L /usr/$(TRIPLE)
endif
IS_HOST := $(if $(CROSS),,1)
BUILD := build/$(TRIPLE)
HOST_BUILD := build/host

# CCACHE=ccache puts a compiler cache in front of every compile (developer machines; CI builds
# without it).
CCACHE ?=
CXX := $(CCACHE) $(CROSS)g++
AR := $(CROSS)ar
LD := $(CROSS)ld
NM := $(CROSS)nm
HOST_CXX := $(CCACHE) g++
PYTHON := /usr/bin/python3

ifeq ($(V),1)
  Q :=
  msg = @:
else
  Q := @
  msg = @printf '  %-8s %s\n' '$(1)' '$(2)'
endif

# ---- flags -----------------------------------------------------------------------------------
# Firmware, HAL and drivers: no exceptions, no RTTI (DESIGN.md section 4). Host programs (sim,
# tools, tests) may use them, because urdfdom, ODE and GoogleTest headers do.
EIGEN_INC := /usr/include/eigen3
GTEST_DIR := /usr/src/googletest/googletest
WARNINGS := -Wall -Wextra -Wshadow -Wdouble-promotion -Wnon-virtual-dtor -Werror
# Debug information: line tables only (-g1) by default, so backtraces, valgrind and profilers keep
# files, lines and functions, for about a quarter less compile time and memory than -g (issue 23,
# tools/build_profile); `make DEBUG_INFO=-g` adds variables for a debugger. The code is the same.
DEBUG_INFO ?= -g1
COMMON_FLAGS := -std=c++20 -O2 $(DEBUG_INFO) -ffp-contract=off $(WARNINGS)
CPPFLAGS := -I. -isystem $(EIGEN_INC) -MMD -MP
FW_CXXFLAGS := $(COMMON_FLAGS) -fno-exceptions -fno-rtti
HOST_CXXFLAGS := $(COMMON_FLAGS)
TEST_CPPFLAGS := -isystem $(GTEST_DIR)/include
LDFLAGS :=

# ---- the robot -------------------------------------------------------------------------------
# `make ROBOT=path/to/robot.urdf` builds everything against another robot. The host tool
# MODEL_GEN (tools/model_gen/) turns it into ROBOT_HEADER, included as "gen/robot_model.h";
# the rules are in firmware/model/model.mk.
ROBOT ?= firmware/robot/atlas_v5.urdf
ifeq ($(wildcard $(ROBOT)),)
  $(error ROBOT=$(ROBOT): no such file)
endif
MODEL_GEN := $(HOST_BUILD)/bin/model-gen
GEN_DIR := $(BUILD)/gen
ROBOT_HEADER := $(GEN_DIR)/robot_model.h
CPPFLAGS += -I$(BUILD)

# ---- setup stamp -----------------------------------------------------------------------------
SETUP_STAMP := build/.setup-$(shell cksum < tools/setup/debian-packages.txt | cut -d' ' -f1)
$(SETUP_STAMP): tools/setup/setup.sh tools/setup/debian-packages.txt
	$(Q)tools/setup/setup.sh --auto
	$(Q)mkdir -p $(@D) && rm -f build/.setup-* && touch $@

.PHONY: setup
setup:
	$(Q)tools/setup/setup.sh
	$(Q)mkdir -p build && rm -f build/.setup-* && touch $(SETUP_STAMP)

# ---- source sets -----------------------------------------------------------------------------
find_cc = $(sort $(shell find $(1) -name '*.cc' $(2) 2>/dev/null))
obj_of = $(patsubst %.cc,$(BUILD)/obj/%.o,$(1))

FIRMWARE_CORE_SRCS := $(call find_cc,firmware,! -path 'firmware/app/*')
FIRMWARE_APP_SRCS := $(call find_cc,firmware/app)
HAL_SRCS := $(call find_cc,hal)
DRIVERS_SRCS := $(call find_cc,drivers)
SIM_HOST_SRCS := $(call find_cc,sim_host,! -name '*_main.cc')

FIRMWARE_CORE_OBJS := $(call obj_of,$(FIRMWARE_CORE_SRCS))
FIRMWARE_APP_OBJS := $(call obj_of,$(FIRMWARE_APP_SRCS))
HAL_OBJS := $(call obj_of,$(HAL_SRCS))
DRIVERS_OBJS := $(call obj_of,$(DRIVERS_SRCS))
SIM_HOST_OBJS := $(call obj_of,$(SIM_HOST_SRCS))
# The objects the embedded rules apply to (forbidden-symbol check).
EMBEDDED_OBJS := $(FIRMWARE_CORE_OBJS) $(FIRMWARE_APP_OBJS) $(HAL_OBJS) $(DRIVERS_OBJS)

LIB_FIRMWARE := $(BUILD)/lib/libfirmware.a
LIB_HAL := $(BUILD)/lib/libhal.a
LIB_DRIVERS := $(BUILD)/lib/libdrivers.a
LIB_SIM_HOST := $(BUILD)/lib/libsim_host.a
# Link order for programs that use the whole stack (dependents first).
STACK_LIBS := $(LIB_DRIVERS) $(LIB_HAL) $(LIB_FIRMWARE)
SIM_LIBS := -lode -lurdfdom_model

# ---- compile rules ---------------------------------------------------------------------------
$(BUILD)/obj/firmware/%.o: firmware/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) $(CPPFLAGS) $(FW_CXXFLAGS) $(EXTRA_CXXFLAGS) -c $< -o $@
$(BUILD)/obj/hal/%.o: hal/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) $(CPPFLAGS) $(FW_CXXFLAGS) $(EXTRA_CXXFLAGS) -c $< -o $@
$(BUILD)/obj/drivers/%.o: drivers/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) $(CPPFLAGS) $(FW_CXXFLAGS) $(EXTRA_CXXFLAGS) -c $< -o $@
$(BUILD)/obj/sim_host/%.o: sim_host/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) $(CPPFLAGS) $(HOST_CXXFLAGS) $(EXTRA_CXXFLAGS) -c $< -o $@
$(BUILD)/obj/tools/%.o: tools/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) $(CPPFLAGS) $(HOST_CXXFLAGS) $(EXTRA_CXXFLAGS) -c $< -o $@
$(BUILD)/obj/tests/%.o: tests/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) $(CPPFLAGS) $(TEST_CPPFLAGS) $(HOST_CXXFLAGS) $(EXTRA_CXXFLAGS) -c $< -o $@

%.a:
	$(call msg,AR,$@)
	$(Q)mkdir -p $(@D) && rm -f $@ && $(AR) rcs $@ $^

$(LIB_FIRMWARE): $(FIRMWARE_CORE_OBJS)
$(LIB_HAL): $(HAL_OBJS)
$(LIB_DRIVERS): $(DRIVERS_OBJS)
$(LIB_SIM_HOST): $(SIM_HOST_OBJS)

# ---- GoogleTest, built from Debian's sources for every toolchain -----------------------------
GTEST_LIB := $(BUILD)/gtest/libgtest.a
GTEST_MAIN_LIB := $(BUILD)/gtest/libgtest_main.a
$(BUILD)/gtest/%.o: $(GTEST_DIR)/src/%.cc | $(SETUP_STAMP)
	$(call msg,CXX,$<)
	$(Q)mkdir -p $(@D) && $(CXX) -std=c++20 -O2 -w -isystem $(GTEST_DIR)/include -I$(GTEST_DIR) \
	  -c $< -o $@
$(GTEST_LIB): $(BUILD)/gtest/gtest-all.o
$(GTEST_MAIN_LIB): $(BUILD)/gtest/gtest_main.o

# ---- tests -----------------------------------------------------------------------------------
# Every folder under tests/ holding *_test.cc files becomes one GoogleTest binary,
# $(BUILD)/bin/test_<folder with / as _>. A fragment may add libraries for it
# (TEST_LIBS_<name> += ...) and mark it host-only (HOST_ONLY_TESTS += <name>), e.g. when it
# needs ODE or MuJoCo. Script tests (executables that exit 0 on success and may print their
# own "N passed, M failed" line) are added to SCRIPT_TESTS (host) or SCRIPT_TESTS_ALL (every
# toolchain); they receive the toolchain variables in their environment.
TEST_SUPPORT_OBJS := $(call obj_of,$(call find_cc,tests/support))
TEST_DIRS := $(sort $(patsubst %/,%,$(dir $(shell find tests -name '*_test.cc' 2>/dev/null))))
test_name = test_$(subst /,_,$(patsubst tests/%,%,$(1)))
HOST_ONLY_TESTS :=
SCRIPT_TESTS :=
SCRIPT_TESTS_ALL :=
BENCHES :=

define test_binary_rule
$(BUILD)/bin/$(call test_name,$(1)): $(call obj_of,$(wildcard $(1)/*_test.cc)) \
  $(TEST_SUPPORT_OBJS) $$(TEST_DEPS_$(call test_name,$(1))) $$(STACK_LIBS) $$(GTEST_MAIN_LIB) $$(GTEST_LIB)
	$$(call msg,LINK,$$@)
	$$(Q)mkdir -p $$(@D) && $$(CXX) $$(LDFLAGS) -o $$@ $$(filter %.o,$$^) \
	  $$(filter-out %.o,$$(TEST_DEPS_$(call test_name,$(1)))) $$(STACK_LIBS) $$(TEST_LIBS_$(call test_name,$(1))) \
	  $$(GTEST_MAIN_LIB) $$(GTEST_LIB) -lpthread
endef

# ---- benchmarks (tools/bench/*_bench.cc, Google Benchmark, host only) ------------------------
BENCH_SRCS := $(call find_cc,tools/bench,-name '*_bench.cc')
BENCH_BINS := $(patsubst tools/bench/%_bench.cc,$(BUILD)/bin/bench_%,$(BENCH_SRCS))
$(BUILD)/bin/bench_%: $(BUILD)/obj/tools/bench/%_bench.o $$(BENCH_DEPS_$$*) $(STACK_LIBS)
	$(call msg,LINK,$@)
	$(Q)mkdir -p $(@D) && $(CXX) $(LDFLAGS) -o $@ $< $(BENCH_DEPS_$*) $(STACK_LIBS) \
	  $(BENCH_LIBS_$*) -lbenchmark -lpthread

# A program is one line in its folder's fragment:
#   $(eval $(call program,$(BUILD)/bin/NAME,MAIN_OBJECT ARCHIVES...[,EXTRA_LINK_FLAGS]))
# links NAME from the objects and archives, in that order, and adds it to PROGRAMS (`make all`).
define program
$(1): $(2)
	$$(call msg,LINK,$$@)
	$$(Q)mkdir -p $$(@D) && $$(CXX) $$(LDFLAGS) -o $$@ $(2) $(3)
PROGRAMS += $(1)
endef
PROGRAMS :=
CHECKS :=

# ---- folder fragments ------------------------------------------------------------------------
MK_FRAGMENTS := $(sort $(shell find firmware hal drivers sim_host tests tools ld -name '*.mk' 2>/dev/null))
include $(MK_FRAGMENTS)

ACTIVE_TEST_DIRS := $(foreach d,$(TEST_DIRS),$(if $(filter $(call test_name,$(d)),$(if $(IS_HOST),,$(HOST_ONLY_TESTS))),,$(d)))
TEST_BINS := $(foreach d,$(ACTIVE_TEST_DIRS),$(BUILD)/bin/$(call test_name,$(d)))
$(foreach d,$(ACTIVE_TEST_DIRS),$(eval $(call test_binary_rule,$(d))))
ACTIVE_SCRIPT_TESTS := $(SCRIPT_TESTS_ALL) $(if $(IS_HOST),$(SCRIPT_TESTS))

# ---- top-level targets -----------------------------------------------------------------------
.PHONY: all test bench clean
all: $(LIB_FIRMWARE) $(LIB_HAL) $(LIB_DRIVERS) $(PROGRAMS) $(CHECKS)

export BUILD CROSS CXX LD NM RUNNER PYTHON IS_HOST FW_CXXFLAGS CPPFLAGS
test: all $(TEST_BINS) $(TEST_SCRIPT_DEPS)
	$(Q)tests/run_tests.sh --runner "$(RUNNER)" \
	  $(foreach b,$(TEST_BINS),--gtest $(b)) $(foreach s,$(ACTIVE_SCRIPT_TESTS),--script $(s))

bench: $(if $(IS_HOST),$(BENCH_BINS) $(BENCH_DEPS))
	$(Q)$(if $(IS_HOST),,echo 'bench: benchmarks run on the host only' >&2; exit 2;)
	$(Q)for b in $(BENCH_BINS); do echo "== $$b"; $$b --benchmark_min_time=0.2 || exit 1; done

clean:
	$(call msg,CLEAN,build/)
	$(Q)rm -rf build/host build/$(TRIPLE)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
