/* fw_state_budget.ld: link-time budgets of the controller's static state (bytes), checked by
 * ld/fw_state.ld. PROVIDE lets a test override one with --defsym. Raising a budget is a
 * deliberate change: give the reason in the commit message. `make size` prints the figures.
 *
 * The current figures (hold-posture controller, `make size`, x86-64 / aarch64) are about
 * 3 KiB controller, 0 qp, 0 planner, 270 KiB buffers, 14 KiB config. The budgets leave room for
 * the controllers on their way: the whole-body QP workspaces (fw::qp::Solver<48, 6, 90> and its
 * problem, a few hundred KiB), the DDP planner (about 0.5 MB at 512 knots, firmware/planner
 * ddp_planner.h), and a factor of two of margin on the buffers. */
PROVIDE(__fw_state_budget = 8M);
PROVIDE(__fw_state_budget_controller = 2M);
PROVIDE(__fw_state_budget_qp = 1M);
PROVIDE(__fw_state_budget_planner = 3M);
PROVIDE(__fw_state_budget_buffers = 1M);
PROVIDE(__fw_state_budget_config = 64K);
