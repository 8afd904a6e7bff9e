/* fw_state_budget.ld: link-time budgets of the controller's static state (bytes), checked by
 * ld/fw_state.ld. PROVIDE lets a test override one with --defsym. Raising a budget is a
 * deliberate change: give the reason in the commit message. `make size` prints the figures.
 *
 * The current figures (`make size`, x86-64 and aarch64 alike): 323 KiB controller (the
 * whole-body controller: estimator, dynamics, ID QP with its workspaces 170 KiB, behaviours),
 * 0 qp and 0 planner (not separate slots yet), 293 KiB buffers, 7 KiB config. Room is left for
 * what is on its way: the flywheel QP (938 KiB, firmware/middle/flywheel_qp.h) under qp, the
 * DDP planner and its plan (583 KiB, firmware/planner/ddp_planner.h) under planner, and a factor
 * of two of margin on the buffers. */
PROVIDE(__fw_state_budget = 8M);
/* controller 2M -> 4M: the standing balance holds the flywheel balance's two LIPFM QPs (0.94 MiB
 * each, firmware/behaviour/flywheel_balance.h; the coronal one is off by default), 3.5 MiB in all. */
PROVIDE(__fw_state_budget_controller = 4M);
PROVIDE(__fw_state_budget_qp = 1M);
PROVIDE(__fw_state_budget_planner = 3M);
PROVIDE(__fw_state_budget_buffers = 1M);
PROVIDE(__fw_state_budget_config = 64K);
