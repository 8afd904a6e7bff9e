#!/usr/bin/env bash
# vcan_bench.sh: `make vcan-bench`: fw-robot against emulated actuators on virtual CAN inside the
# user-mode Linux kernel, with fault injection and an independent candump cross-check.
#
# Boots the bench kernel (uml_run.sh) with one vcan bus per bus of the robot configuration
# (firmware/app/config/atlas_v5.conf with canN -> vcanN) plus three for the SocketCAN suites,
# runs bench_job.sh there, then judges the results on the host with vcan-bench-check. Prints
# one line per check and per bus, then
#   vcan-bench: cycles=N tx=N rx=N lost=N stale_events=N damping_after_fault_cycles=N result=PASS|FAIL
# and, for `make test`, "N passed, M failed". Exit status 0 on PASS.
# Environment: BUILD (default build/host), VCAN_BENCH_CYCLES (default 500; the fault cycles
# scale with it).
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${BUILD:-build/host}
bin=$root/$build/bin
out=$root/$build/vcan_bench
cycles=${VCAN_BENCH_CYCLES:-500}
malformed_at=$((cycles * 13 / 17))      # 382 of 500
silence_at=$((cycles * 15 / 17))        # 441
bus_off_at=$((cycles * 16 / 17))        # 470
restart_after=$((cycles / 34))          # 14
silence_joint=l_arm_elx
malformed_bus=left_leg
bus_off_bus=right_arm

for b in fw-robot vcan-emulator vcan-bench-check test_hal_conformance test_hal_socketcan; do
  if [[ ! -x $bin/$b ]]; then echo "vcan-bench: $bin/$b missing (run make first)" >&2; exit 2; fi
done
stage=$root/$build/vcan_bench_stage
rm -rf "$stage" && mkdir -p "$stage"
conf=$stage/bench.conf
# The robot's configuration with the bench's interfaces, and a reply deadline for a slow kernel:
# the user-mode kernel needs a few ms per cycle (several processes on one virtual CPU), so
# the free-running loop waits up to 300 ms for replies instead of the robot's 2 ms.
sed -E -e 's/\bif=can([0-9]+)/if=vcan\1/' -e 's/\breply_deadline_us=[0-9]+/reply_deadline_us=300000/' \
  firmware/app/config/atlas_v5.conf >"$conf"
vcans=$(awk '$1 == "bus" { fd = 0; for (i = 3; i <= NF; ++i) { if ($i ~ /^if=/) n = substr($i, 4); if ($i == "fd=yes") fd = 1 }
               printf "%s%s:%d", sep, n, fd ? 72 : 16; sep = "," }' "$conf")
vcans="$vcans,vcanfd:72,vcancl:16,vcanlink:72"
candump_if=$(awk '$1 == "bus" { for (i = 3; i <= NF; ++i) if ($i ~ /^if=/) { print substr($i, 4); exit } }' "$conf")

job_params() {
  cat <<PARAMS
BIN=$bin
CONF=$conf
CYCLES=$cycles
SILENCE=$silence_joint@$silence_at
MALFORMED=$malformed_bus@$malformed_at
BUS_OFF=$bus_off_bus@$bus_off_at
RESTART_AFTER=$restart_after
FAULT_FREE=$((silence_at + 1))
CANDUMP_IF=$candump_if
CONF_FD_IF=vcanfd
CONF_CLASSIC_IF=vcancl
LINK_IF=vcanlink
FW_ROBOT_FLAGS="${VCAN_BENCH_FW_FLAGS:-}"
PARAMS
}
t0=$(date +%s.%N)
job_params >"$stage/params.sh"
VCAN_BENCH_PARAMS=$stage/params.sh tools/vcan_bench/uml_run.sh "$out" "$vcans" tools/vcan_bench/bench_job.sh 600
urc=$?
t1=$(date +%s.%N)
pass=0; fail=0
note() { if [[ $1 == ok ]]; then pass=$((pass + 1)); else fail=$((fail + 1)); fi; printf 'check: %-34s %s  %s\n' "$2" "$([[ $1 == ok ]] && echo 'ok  ' || echo FAIL)" "$3"; }
if [[ $urc -ne 0 ]]; then
  note fail "bench kernel ran the job" "uml_run exit $urc (see $out/console.log, $out/guest.log)"
  echo "vcan-bench: cycles=0 tx=0 rx=0 lost=0 stale_events=0 damping_after_fault_cycles=0 result=FAIL"
  echo "$pass passed, $((fail)) failed"
  exit 1
fi
# The suites must have run their real-kernel cases (named ...Vcan...), none skipped.
for suite in conformance socketcan; do
  log=$out/$suite.log
  rc=$(cat "$out/$suite.rc" 2>/dev/null || echo 99)
  ran=$(grep -cE '^\[       OK \] .*Vcan' "$log" 2>/dev/null); ran=${ran:-0}
  skipped=$(grep -cE '^\[  SKIPPED \] .*Vcan' "$log" 2>/dev/null); skipped=${skipped:-0}
  summary=$(grep -E '^\[  (PASSED|FAILED) +\]' "$log" | head -2 | tr -s ' ' | tr '\n' ' ')
  what="SocketCAN $suite suite on vcan"
  if [[ $rc -eq 0 && $ran -gt 0 && $skipped -eq 0 ]]; then note ok "$what" "$ran real-kernel cases passed; ${summary}"
  else note fail "$what" "exit $rc, $ran real-kernel cases passed, $skipped skipped (see $log)"; fi
done
if [[ $(cat "$out/fw-robot.rc" 2>/dev/null) == 0 ]]; then note ok "fw-robot exit status" "0"
else note fail "fw-robot exit status" "$(cat "$out/fw-robot.rc" 2>/dev/null) (see $out/fw-robot.log)"; fi
"$bin/vcan-bench-check" --config "$conf" --fw "$out/fw-robot.txt" --emu "$out/emulator.txt" \
  --candump "$out/candump.log" --candump-bus 0 --cycles "$cycles" --silence "$silence_joint@$silence_at" \
  --malformed "$malformed_bus@$malformed_at" --bus-off "$bus_off_bus@$bus_off_at" \
  --restart-after "$restart_after" >"$out/check.txt"
crc=$?
grep -v '^vcan-bench: cycles=' "$out/check.txt"
grep -h '^rt: ' "$out/fw-robot.log" 2>/dev/null | sed 's/^/vcan-bench: (bench kernel, free-run) /' 
pass=$((pass + $(grep -c '^check: .* ok  ' "$out/check.txt")))
fail=$((fail + $(grep -c '^check: .* FAIL ' "$out/check.txt")))
[[ $crc -le 1 ]] || fail=$((fail + 1))
# The short absolute-time run (no devices): what a 1 ms timer loop gets in this kernel.
if [[ -s $out/fw-robot-rt.txt ]]; then
  grep '^fw-robot: timing' "$out/fw-robot-rt.txt" | sed 's/^fw-robot: timing/vcan-bench: (bench kernel, 1 kHz absolute-time loop, 200 cycles)/'
fi
read -r s e <"$out/fw-robot.time" 2>/dev/null || { s=0; e=0; }
awk -v s="$s" -v e="$e" -v c="$cycles" -v a="$t0" -v b="$t1" 'BEGIN {
  printf "vcan-bench: timing fw-robot %d free-run cycles in %.2f s (%.0f us/cycle), bench kernel total %.1f s\n", c, e - s, (e - s) / c * 1e6, b - a }'
if [[ -s $out/timeline.txt ]]; then
  awk -v a="$t0" '{ t[$1] = $2 } END {
    printf "vcan-bench: timing boot+modules+buses %.1f s, SocketCAN suites %.1f s, bench %.1f s, rt run %.1f s\n",
      t["job_start"] - a, t["suites_done"] - t["job_start"], t["bench_done"] - t["suites_done"], t["rt_done"] - t["bench_done"] }' \
    "$out/timeline.txt"
fi
final=$(grep '^vcan-bench: cycles=' "$out/check.txt")
if [[ $fail -gt 0 ]]; then final=${final/result=PASS/result=FAIL}; fi
echo "${final:-vcan-bench: cycles=0 tx=0 rx=0 lost=0 stale_events=0 damping_after_fault_cycles=0 result=FAIL}"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
