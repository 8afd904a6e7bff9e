#!/usr/bin/env bash
# run_timing.sh: `make timing`: records the standard scenarios with the simulation, replays them
# through the robot's controller under callgrind (fw-timing), prints per-component instruction
# counts per tick and checks them against tools/timing/budget.txt (exit 1 naming the component
# over budget).
#
#   tools/timing/run_timing.sh [--ticks N] [--out DIR] [--budget FILE] [--extra FW_TIMING_ARG]...
# Recordings (sim --record, seed 1, whole-body scenarios), written to DIR (default
# build/host/timing). Each is replayed from tick 0 and counted from the tick after "@":
#   stand     2.0 s standing balance; counted 1.40-2.00 s: the end of the hold-posture start-up,
#             the hand-over (t = 1.5 s) and double-support balance
#   push      2.6 s standing balance, a lateral push of 800 N for 0.1 s at t = 2.0 s on the
#             pelvis; counted 1.95-2.60 s: about 0.2 s on one foot, six contact switches, recovery
#   one_foot  5.9 s of the one_foot scenario (CoM over the left foot, the right foot lifts);
#             counted 4.60-5.90 s: the unloading of the right foot, the contact switch, single
#             support
#   walk      5.2 s of scenario walk at 0.4 m/s (0.8 s steps; first liftoff at 3.3 s); counted
#             3.60-5.20 s: two steps (swings, touchdowns, weight transfers); the replans run
#             after their tick (deferred planner) and are not in the tick counts: the --planner
#             case ddp counts them per call
# --planner adds the high and middle levels per call (tools/timing/planner_cases.h), --ik the QP
# inverse kinematics per step (tools/timing/ik_cases.h).
# The coverage table of the report counts double/single support and switches from the recorded
# foot force/torque frames (normal force > 100 N).
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build/host}
out=$BUILD/timing
budget=tools/timing/budget.txt
ticks=0
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ticks) ticks=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
    --extra) extra+=("$2"); shift 2 ;;
    *) echo "run_timing: unknown argument $1" >&2; exit 2 ;;
  esac
done
sim=$BUILD/bin/sim
timing=$BUILD/bin/fw-timing
for b in "$sim" "$timing"; do
  [[ -x $b ]] || { echo "run_timing: $b missing (make timing builds it)" >&2; exit 2; }
done
command -v valgrind >/dev/null || { echo "run_timing: valgrind not installed (make setup)" >&2; exit 2; }
mkdir -p "$out"
rm -rf "$out/cg" && mkdir -p "$out/cg"

record() {
  local name=$1; shift
  "$sim" --quiet --seed 1 --record "$out/$name.rec" "$@" > "$out/$name.sim.txt"
}
record stand --scenario stand --duration 2.0
record push --scenario stand --duration 2.6 --push t=2.0,body=pelvis,fx=0,fy=800,fz=0,dur=0.1
record one_foot --scenario one_foot --duration 5.9
record walk --scenario walk --walk-speed 0.4 --duration 5.2

args=(--callgrind-out "$out/cg/cg.out" --report "$out/report.txt" --per-tick "$out/per_tick.txt"
      --recording "stand=$out/stand.rec@1400" --recording "push=$out/push.rec@1950"
      --recording "one_foot=$out/one_foot.rec@4600" --recording "walk=$out/walk.rec@3600" --planner --ik)
[[ $ticks != 0 ]] && args+=(--ticks "$ticks")
[[ -n $budget ]] && args+=(--budget "$budget")
args+=(${extra[@]+"${extra[@]}"})
set +e
valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no --log-file="$out/valgrind.log" \
  --callgrind-out-file="$out/cg/cg.out" "$timing" "${args[@]}"
rc=$?
set -e
rm -rf "$out/cg"
echo "  report: $out/report.txt, per tick: $out/per_tick.txt, valgrind log: $out/valgrind.log"
exit $rc
