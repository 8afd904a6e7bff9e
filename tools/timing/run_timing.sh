#!/usr/bin/env bash
# run_timing.sh: `make timing`: records the standard scenarios with the simulation, replays them
# through the robot's controller under callgrind (fw-timing), prints per-component instruction
# counts per tick and checks them against tools/timing/budget.txt (exit 1 naming the component
# over budget).
#
#   tools/timing/run_timing.sh [--ticks N] [--out DIR] [--budget FILE]
# Recordings (sim --record, seed 1, default options), written to DIR (default build/host/timing):
#   stand  3 s standing on flat ground (double support throughout)
#   push   3 s, a lateral push of 1000 N for 0.1 s at t = 1 s on the pelvis: about 1 s on one
#          foot and back, four contact switches (the robot recovers)
#   fall   4 s, 1200 N for 0.1 s: single support, flight phases and many contact switches while
#          the hold-posture robot falls (the extreme inputs)
# The coverage table of the report counts double/single support and switches from the recorded
# foot force/torque frames (normal force > 100 N).
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build/host}
out=$BUILD/timing
budget=tools/timing/budget.txt
ticks=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ticks) ticks=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --budget) budget=$2; shift 2 ;;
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
record stand --duration 3
record push --duration 3 --push t=1.0,body=pelvis,fx=0,fy=1000,fz=0,dur=0.1
record fall --duration 4 --push t=1.0,body=pelvis,fx=0,fy=1200,fz=0,dur=0.1

args=(--callgrind-out "$out/cg/cg.out" --report "$out/report.txt" --per-tick "$out/per_tick.txt"
      --recording "stand=$out/stand.rec" --recording "push=$out/push.rec" --recording "fall=$out/fall.rec")
[[ $ticks != 0 ]] && args+=(--ticks "$ticks")
[[ -n $budget ]] && args+=(--budget "$budget")
set +e
valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no --log-file="$out/valgrind.log" \
  --callgrind-out-file="$out/cg/cg.out" "$timing" "${args[@]}"
rc=$?
set -e
rm -rf "$out/cg"
echo "  report: $out/report.txt, per tick: $out/per_tick.txt, valgrind log: $out/valgrind.log"
exit $rc
