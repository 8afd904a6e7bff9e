#!/usr/bin/env bash
# replay_cross_test.sh (cross toolchains): the cross-built fw-replay, under qemu, replays a host
# simulation recording and must match the host replay's command stream bit for bit (the
# decision recorded in README "Timing": -ffp-contract=off, no fast-math, Eigen vectorisation as
# built); it also reproduces the commands the host simulation recorded.
set -u
out=$BUILD/replay_cross_test; mkdir -p "$out"
host=build/host/bin
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [[ -n ${2:-} ]] && echo "$2"; }
field() { grep -oE "(^| )$1=[^ ]+" <<<"$2" | head -1 | cut -d= -f2; }

# The whole-body controller: standing balance (hand-over at 1.5 s), a lateral push of 800 N for
# 0.1 s at 1.7 s (single support, contact switches).
"$host/sim" --quiet --scenario stand --duration 2 --push t=1.7,body=pelvis,fx=0,fy=800,fz=0,dur=0.1 --record "$out/push.rec" > /dev/null \
  || { bad "host sim --record"; echo "$pass passed, $fail failed"; exit 1; }
"$host/fw-replay" --in "$out/push.rec" --out "$out/host.cmd" > /dev/null || bad "host replay"
# shellcheck disable=SC2086
text=$($RUNNER "$BUILD/bin/fw-replay" --in "$out/push.rec" --out "$out/target.cmd"); rc=$?
if [[ $rc -eq 0 && $(field recorded_mismatches "$text") == 0 && $(field ticks "$text") == 2000 ]]; then
  ok "$CROSS replay reproduces the host simulation's 2000 commands"
else bad "$CROSS replay vs recorded commands" "$text"; fi
cmp_text=$("$host/fw-replay" --compare "$out/host.cmd" "$out/target.cmd"); rc=$?
if [[ $rc -eq 0 && $(field identical "$cmp_text") == yes ]] && cmp -s "$out/host.cmd" "$out/target.cmd"; then
  ok "$CROSS and host command streams are bit-identical"
else bad "$CROSS vs host streams" "$cmp_text"; fi
# shellcheck disable=SC2086
bench=$($RUNNER "$BUILD/bin/fw-robot" --bench "$out/push.rec" --no-rt 2>&1); rc=$?
if [[ $rc -eq 0 ]] && grep -q 'status=ok' <<<"$bench" && grep -qE '^bench: tick ' <<<"$bench"; then ok "$CROSS fw-robot --bench runs"
else bad "$CROSS fw-robot --bench" "$bench"; fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
