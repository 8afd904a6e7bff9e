#!/bin/sh
# bench_job.sh: what the vcan bench runs inside the user-mode Linux kernel (see vcan_bench.sh).
# Working directory: the checkout; FW_OUT: the host folder for results; FW_PARAMS: a file that sets
# BIN, CONF, CYCLES, SILENCE, MALFORMED, BUS_OFF, RESTART_AFTER, FAULT_FREE, CANDUMP_IF,
# CONF_FD_IF, CONF_CLASSIC_IF, LINK_IF.
. "$FW_PARAMS"
out=$FW_OUT
stamp() { echo "$1 $(date +%s.%N)" >>"$out/timeline.txt"; }
stamp job_start

# 1. The bus conformance suite and the link tests against the real kernel's SocketCAN.
FW_CONFORMANCE_VCAN=$CONF_FD_IF FW_CONFORMANCE_VCAN_CLASSIC=$CONF_CLASSIC_IF \
  "$BIN/test_hal_conformance" >"$out/conformance.log" 2>&1
echo $? >"$out/conformance.rc"
FW_VCAN_LINK_TESTS=$LINK_IF "$BIN/test_hal_socketcan" >"$out/socketcan.log" 2>&1
echo $? >"$out/socketcan.rc"

stamp suites_done
# 2. The bench: candump on one bus, the emulator, fw-robot free-running, then the reports.
candump -L -d -r 4194304 "$CANDUMP_IF" >"$out/candump.log" 2>"$out/candump.err" &
dump_pid=$!
"$BIN/vcan-emulator" --config "$CONF" --silence "$SILENCE" --malformed "$MALFORMED" --bus-off "$BUS_OFF" \
  --restart-after "$RESTART_AFTER" --ready "$out/emulator.ready" --report "$out/emulator.txt" \
  >"$out/emulator.log" 2>&1 &
emu_pid=$!
i=0
while [ ! -e "$out/emulator.ready" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
start=$(date +%s.%N)
"$BIN/fw-robot" --config "$CONF" --free-run $FW_ROBOT_FLAGS --cycles "$CYCLES" --fault-free-cycles "$FAULT_FREE" \
  --report "$out/fw-robot.txt" >"$out/fw-robot.log" 2>&1
echo $? >"$out/fw-robot.rc"
end=$(date +%s.%N)
echo "$start $end" >"$out/fw-robot.time"
sleep 0.3
kill -TERM $emu_pid 2>/dev/null
wait $emu_pid
# candump reads one frame per system call and falls behind in this slow kernel: let it drain
# its socket buffer (the capture stops growing for 1 s) before stopping it; at most 120 s.
last=-1; i=0
while [ $i -lt 240 ]; do
  now=$(wc -c <"$out/candump.log")
  if [ "$now" = "$last" ]; then break; fi
  last=$now; sleep 1; i=$((i + 1))
done
kill -TERM $dump_pid 2>/dev/null
wait $dump_pid
stamp bench_done
# The real-time set-up as this kernel allows it (a separate short run, absolute-time loop).
"$BIN/fw-robot" --config "$CONF" --cycles 200 --report "$out/fw-robot-rt.txt" >"$out/fw-robot-rt.log" 2>&1
stamp rt_done
exit 0
