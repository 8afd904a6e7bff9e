#!/usr/bin/env bash
# fw_robot_cli_test.sh: fw-robot's command line and exit statuses (issue 17 items 4, 9, 14): bad
# counts, configurations and report paths stop before anything is opened (exit 2) with a message
# naming the option or line; a host without SocketCAN exits 3 at once instead of retrying for ever.
# Prints "N passed, M failed".
set -u
root=$(cd "$(dirname "$0")/../../.." && pwd)
robot="$root/${BUILD:-build/host}/bin/fw-robot"
conf="$root/firmware/app/config/atlas_v5.conf"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect RC SUBSTRING ARGS...: fw-robot ARGS exits RC within 20 s and stderr holds SUBSTRING.
expect() {
  local want=$1 text=$2; shift 2
  local err; err=$(timeout 20 ${RUNNER:-} "$robot" "$@" 2>&1 >/dev/null); local rc=$?
  if [[ $rc -ne $want ]]; then bad "fw-robot $*: exit $rc, expected $want ($err)"; return; fi
  if [[ $err != *"$text"* ]]; then bad "fw-robot $*: message lacks '$text': $err"; return; fi
  ok
}
expect 2 "--cycles: '-1' is not a whole number in [1, 1000000000000]" --config "$conf" --no-rt --cycles -1
expect 2 "--cycles: '0' is not a whole number" --config "$conf" --no-rt --cycles 0
expect 2 "--cycles: '1e3' is not a whole number" --config "$conf" --no-rt --cycles 1e3
expect 2 "--bench-repeat: '0' is not a whole number in [1, 1000]" --bench x.tick --bench-repeat 0
expect 2 "--report: cannot write /proc/nope/r.txt" --config "$conf" --no-rt --cycles 1 --report /proc/nope/r.txt
expect 2 "firmware/app: a directory, not a configuration file" --config "$root/firmware/app" --no-rt --cycles 1
printf 'bus a if=can0 nominal_bps=1000000\nactuator j\0 bus=a\n' >"$tmp/nul.conf"
expect 2 "nul.conf:2: NUL byte 0x00 in column 11" --config "$tmp/nul.conf" --no-rt --cycles 1
sed '0,/tau=-900:900/s//tau=500:900/' "$conf" >"$tmp/off.conf"
expect 2 "actuator l_leg_hpx: tau=500:900 must contain 0" --config "$tmp/off.conf" --no-rt --cycles 1
sed 's/ tau=-900:900 damping_kd=90/ tau=-10:10 damping_kd=9/' "$conf" >"$tmp/weak.conf"
expect 2 "tau=-10:10 does not cover the robot model's effort limit" --config "$tmp/weak.conf" --no-rt --cycles 1

# Without AF_CAN (this kind of host: DESIGN.md section 6) the buses can never open: exit 3 at
# once, saying so, and never "retrying while running" for ever.
if [[ -z ${RUNNER:-} ]] && ! /usr/bin/python3 -c 'import socket; socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)' 2>/dev/null; then
  expect 3 "this kernel has no SocketCAN" --config "$conf" --no-rt
else
  ok  # a kernel with CAN: covered by the vcan bench
fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
