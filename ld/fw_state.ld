/* fw_state.ld: gathers the controller's static state into the section .fw_state, placed right
 * after .bss by INSERT (the default linker script stays in force; this only adds to it).
 *
 * Input: the sections .bss.fw_state.<component> that FW_STATE_SECTION(component) gives the
 * composition root's StaticSlot objects (firmware/app/static_state.h). A -T script with INSERT
 * is mapped before the default script, so these patterns win over the default .bss.* pattern.
 * Output: one NOBITS section, page aligned at both ends (MAXPAGESIZE: 4 KiB x86-64, 64 KiB
 * aarch64) so that mlock() of [__fw_state_start, __fw_state_end) locks exactly these pages,
 * with start/end symbols per component. The link fails when the state, or one component of it,
 * outgrows its budget in ld/fw_state_budget.ld. */
INCLUDE ld/fw_state_budget.ld

SECTIONS
{
  .fw_state (NOLOAD) : ALIGN(CONSTANT(MAXPAGESIZE))
  {
    __fw_state_start = .;
    __fw_state_controller_start = .;
    KEEP(*(.bss.fw_state.controller .bss.fw_state.controller.*))
    __fw_state_controller_end = .;
    __fw_state_qp_start = .;
    KEEP(*(.bss.fw_state.qp .bss.fw_state.qp.*))
    __fw_state_qp_end = .;
    __fw_state_planner_start = .;
    KEEP(*(.bss.fw_state.planner .bss.fw_state.planner.*))
    __fw_state_planner_end = .;
    __fw_state_buffers_start = .;
    KEEP(*(.bss.fw_state.buffers .bss.fw_state.buffers.*))
    __fw_state_buffers_end = .;
    __fw_state_config_start = .;
    KEEP(*(.bss.fw_state.config .bss.fw_state.config.*))
    __fw_state_config_end = .;
    __fw_state_other_start = .;
    KEEP(*(.bss.fw_state.*))
    __fw_state_other_end = .;
    __fw_state_used_end = .;
    . = ALIGN(CONSTANT(MAXPAGESIZE));
    __fw_state_end = .;
  }
}
INSERT AFTER .bss;

ASSERT(__fw_state_used_end - __fw_state_start <= __fw_state_budget,
       "fw_state: the controller's static state exceeds its budget (ld/fw_state_budget.ld)");
ASSERT(__fw_state_controller_end - __fw_state_controller_start <= __fw_state_budget_controller,
       "fw_state: component controller exceeds its budget (ld/fw_state_budget.ld)");
ASSERT(__fw_state_qp_end - __fw_state_qp_start <= __fw_state_budget_qp,
       "fw_state: component qp exceeds its budget (ld/fw_state_budget.ld)");
ASSERT(__fw_state_planner_end - __fw_state_planner_start <= __fw_state_budget_planner,
       "fw_state: component planner exceeds its budget (ld/fw_state_budget.ld)");
ASSERT(__fw_state_buffers_end - __fw_state_buffers_start <= __fw_state_budget_buffers,
       "fw_state: component buffers exceeds its budget (ld/fw_state_budget.ld)");
ASSERT(__fw_state_config_end - __fw_state_config_start <= __fw_state_budget_config,
       "fw_state: component config exceeds its budget (ld/fw_state_budget.ld)");
