#!/usr/bin/env bash
# replay_cross_test.sh (cross toolchains): the cross-built fw-replay, under qemu, replays host
# simulation recordings (the decision recorded in README "Timing": -ffp-contract=off, no
# fast-math, Eigen vectorisation as built):
#   hold posture (scenario flat): the aarch64 command stream equals the host's bit for bit
#   whole-body control (scenario stand with a push): within 1e-6 of the host's in every command
#     value (rad, rad/s, Nm, Nm/rad, Nms/rad); measured 3.6e-10 Nm. Not bit for bit: Eigen's
#     NEON multiply-add is fused on aarch64 (vfmaq), SSE2's is not, whatever -ffp-contract says.
set -u
out=$BUILD/replay_cross_test; mkdir -p "$out"
host=build/host/bin
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [[ -n ${2:-} ]] && echo "$2"; }
field() { grep -oE "(^| )$1=[^ ]+" <<<"$2" | head -1 | cut -d= -f2; }

"$host/sim" --quiet --duration 1.5 --push t=0.5,body=pelvis,fx=0,fy=1000,fz=0,dur=0.1 --record "$out/hold.rec" > /dev/null \
  || { bad "host sim --record (flat)"; echo "$pass passed, $fail failed"; exit 1; }
"$host/fw-replay" --in "$out/hold.rec" --out "$out/hold_host.cmd" > /dev/null || bad "host replay (flat)"
# shellcheck disable=SC2086
text=$($RUNNER "$BUILD/bin/fw-replay" --in "$out/hold.rec" --out "$out/hold_target.cmd"); rc=$?
# The recordings hold every cycle from the start-up gate on (cycle 1): 1499 of 1.5 s, 1999 of 2 s.
if [[ $rc -eq 0 && $(field recorded_mismatches "$text") == 0 && $(field ticks "$text") == 1499 ]]; then
  ok "$CROSS hold-posture replay reproduces the host simulation's 1499 commands bit for bit"
else bad "$CROSS hold-posture replay vs recorded commands" "$text"; fi
if cmp -s "$out/hold_host.cmd" "$out/hold_target.cmd"; then ok "$CROSS and host hold-posture streams are bit-identical"
else bad "$CROSS vs host hold-posture streams" "$("$host/fw-replay" --compare "$out/hold_host.cmd" "$out/hold_target.cmd")"; fi

# The whole-body controller: standing balance (hand-over at 1.5 s), a lateral push of 800 N for
# 0.1 s at 1.7 s (single support, contact switches).
"$host/sim" --quiet --scenario stand --duration 2 --push t=1.7,body=pelvis,fx=0,fy=800,fz=0,dur=0.1 --record "$out/push.rec" > /dev/null \
  || { bad "host sim --record"; echo "$pass passed, $fail failed"; exit 1; }
"$host/fw-replay" --in "$out/push.rec" --out "$out/host.cmd" > /dev/null || bad "host replay"
# shellcheck disable=SC2086
text=$($RUNNER "$BUILD/bin/fw-replay" --in "$out/push.rec" --out "$out/target.cmd" --no-check); rc=$?
if [[ $rc -eq 0 && $(field ticks "$text") == 1999 && $(field non_ok "$text") == 0 ]]; then
  ok "$CROSS whole-body replay: 1999 ticks, all ok"
else bad "$CROSS whole-body replay" "$text"; fi
cmp_text=$("$host/fw-replay" --compare "$out/host.cmd" "$out/target.cmd" --tolerance-abs 1e-6); rc=$?
if [[ $rc -eq 0 && $(field same_length "$cmp_text") == yes && $(field status_mismatches "$cmp_text") == 0 ]]; then
  ok "$CROSS and host whole-body streams agree within 1e-6 (max_abs=$(field max_abs "$cmp_text"), identical=$(field identical "$cmp_text"))"
else bad "$CROSS vs host whole-body streams" "$cmp_text"; fi
# shellcheck disable=SC2086
bench=$($RUNNER "$BUILD/bin/fw-robot" --bench "$out/push.rec" --no-rt 2>&1); rc=$?
if [[ $rc -eq 0 ]] && grep -q 'status=ok' <<<"$bench" && grep -qE '^bench: tick ' <<<"$bench"; then ok "$CROSS fw-robot --bench runs"
else bad "$CROSS fw-robot --bench" "$bench"; fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
