#!/bin/bash
# push_sweep_test.sh: the push sweep tool recovers a 40 N s forward push (one trial) and rejects
# bad options. Prints "N passed, M failed".
set -u
bin="${BUILD:-build/host}/bin/push_sweep"
pass=0; fail=0
check() { if eval "$2"; then pass=$((pass+1)); else echo "FAIL: $1"; fail=$((fail+1)); fi; }
out=$("$bin" --directions front --max 40 --resolution 50 2>&1); rc=$?
check "runs" "[ $rc -eq 0 ]"
check "40 N s front recovered" "grep -q 'front       >= 40.0' <<< \"\$out\""
check "trial line" "grep -qE 'front +40.0 N s: recovered' <<< \"\$out\""
"$bin" --directions up >/dev/null 2>&1; rc=$?
check "bad direction exits 2" "[ $rc -eq 2 ]"
"$bin" --max -3 >/dev/null 2>&1; rc=$?
check "bad max exits 2" "[ $rc -eq 2 ]"
# Issue 17 items 6 (push_sweep) and 7: --max inf crashed ODE (SIGABRT), --resolution 1e-20 never
# ended, a push shorter than half a physics step applied nothing and counted as recovered. Each
# is a usage error (exit 2) now, within seconds.
for bad in "--max inf" "--max 1e308" "--resolution 1e-20" "--push-duration 0.0004" "--push-duration 0.0015" \
           "--directions front,up" "--force-comp maybe" "--mass-scale pelvis=0"; do
  # shellcheck disable=SC2086
  err=$(timeout 30 "$bin" --directions front $bad 2>&1 >/dev/null); rc=$?
  check "$bad exits 2 with a message (rc=$rc: $err)" "[ $rc -eq 2 ] && [[ \"\$err\" == push_sweep:* ]]"
done
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
