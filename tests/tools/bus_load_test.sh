#!/usr/bin/env bash
# bus_load_test.sh: the bus-load tool passes its 70 % check for the default wiring at 1 kHz,
# fails it for classic CAN at 1 kHz, and rejects bad options.
set -u
bin=$BUILD/bin/bus_load
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }

out=$("$bin" --check 0.7); rc=$?
echo "$out"
[[ $rc -eq 0 ]]; report $? "default wiring at 1 kHz is under 70 % on every bus"
[[ $(grep -c '^[0-9] ' <<<"$out") -eq 5 ]]; report $? "five buses listed"
grep -q 'left_leg .* 6 .* 1 .* 13 ' <<<"$out"; report $? "left leg bus: 6 actuators, 1 sensor, 13 frames"

"$bin" --classic --check 0.7 >/dev/null; rc=$?
[[ $rc -eq 1 ]]; report $? "classic 1 Mbit/s at 1 kHz exceeds 70 % (about two actuators per bus)"

"$bin" --rate 500 --data-bps 5000000 --check 0.7 >/dev/null; rc=$?
[[ $rc -eq 0 ]]; report $? "FD 1/5 Mbit/s at 500 Hz is under 70 %"

"$bin" --bogus >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]]; report $? "unknown option is an error"
"$bin" --rate -3 >/dev/null 2>&1; rc=$?
[[ $rc -eq 2 ]]; report $? "bad value is an error"
# Issue 17 item 15: --check nan disabled the check (exit 0), --data-bps 1 was silently raised to
# the nominal rate, --rate 1e-300 printed a 300-digit period. Each is a usage error now.
for bad in "--check nan" "--check inf" "--check 0" "--data-bps 1" "--rate 1e-300" "--rate 1e9" "--nominal-bps 1e6" \
           "--nominal-bps 1000000 --data-bps 500000" "--classic --data-bps 5000000" "--check"; do
  # shellcheck disable=SC2086
  err=$("$bin" $bad 2>&1 >/dev/null); rc=$?
  [[ $rc -eq 2 && $err == bus_load:* ]]; report $? "bus_load $bad: exit 2 with a message ($err)"
done
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
