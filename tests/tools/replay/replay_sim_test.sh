#!/usr/bin/env bash
# replay_sim_test.sh: deterministic replay of simulation recordings on the host: `sim --record`
# twice gives the same file; fw-replay reproduces the simulation's commands bit for bit; the same
# binary and recording give the same command bytes twice and with wall-clock pacing; fw-robot's
# benchmark mode reads the recording.
set -u
out=$BUILD/replay_test; mkdir -p "$out"
sim=$BUILD/bin/sim; replay=$BUILD/bin/fw-replay; robot=$BUILD/bin/fw-robot
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [[ -n ${2:-} ]] && echo "$2"; }
field() { grep -oE "(^| )$1=[^ ]+" <<<"$2" | head -1 | cut -d= -f2; }

# Whole-body standing balance (hand-over at 1.5 s) and a lateral push of 800 N for 0.1 s at 1.7 s.
push="t=1.7,body=pelvis,fx=0,fy=800,fz=0,dur=0.1"
"$sim" --quiet --scenario stand --duration 2 --push "$push" --record "$out/push.rec" > /dev/null || bad "sim --record"
"$sim" --quiet --scenario stand --duration 2 --push "$push" --record "$out/push2.rec" > /dev/null || bad "sim --record again"
if cmp -s "$out/push.rec" "$out/push2.rec"; then ok "sim --record twice: identical recordings"; else bad "sim recordings differ"; fi
size=$(stat -c %s "$out/push.rec")
# 2000 cycles, recorded from cycle 1 on: the robot loop enables the motors (and resets the
# controller) once every actuator answered cycle 0.
if (( size > 1999 * 1000 )); then ok "recording holds 1999 ticks ($size bytes)"; else bad "recording size $size"; fi

text=$("$replay" --in "$out/push.rec" --out "$out/a.cmd"); rc=$?
if [[ $rc -eq 0 && $(field ticks "$text") == 1999 && $(field recorded_compared "$text") == 1999 && $(field recorded_mismatches "$text") == 0 ]]; then
  ok "replay reproduces all 1999 recorded commands bit for bit"
else bad "replay vs recorded commands" "$text"; fi
text2=$("$replay" --in "$out/push.rec" --out "$out/b.cmd")
if cmp -s "$out/a.cmd" "$out/b.cmd" && [[ $(field digest "$text") == $(field digest "$text2") ]]; then ok "same binary, same recording: identical command bytes"
else bad "two replays differ"; fi

"$replay" --in "$out/push.rec" --out "$out/fast.cmd" --ticks 300 > /dev/null
"$replay" --in "$out/push.rec" --out "$out/slow.cmd" --ticks 300 --pace-us 100 --jitter-us 400 --seed 3 > /dev/null
if cmp -s "$out/fast.cmd" "$out/slow.cmd"; then ok "paced replay (0.1-0.5 ms between ticks) gives the same bytes"; else bad "pacing changed the output"; fi
cmp_text=$("$replay" --compare "$out/a.cmd" "$out/b.cmd"); rc=$?
if [[ $rc -eq 0 && $(field identical "$cmp_text") == yes ]]; then ok "--compare: identical"; else bad "--compare" "$cmp_text"; fi
cmp_text=$("$replay" --compare "$out/a.cmd" "$out/fast.cmd"); rc=$?
if [[ $rc -ne 0 && $(field same_length "$cmp_text") == no ]]; then ok "--compare: a shorter stream is not identical"; else bad "--compare length" "$cmp_text"; fi

bench=$("$robot" --bench "$out/push.rec" --no-rt 2>&1); rc=$?
if [[ $rc -eq 0 ]] && grep -qE '^bench: tick +[0-9.]+ +[0-9.]+ +[0-9.]+' <<<"$bench" && grep -qE '^bench: behaviour ' <<<"$bench" && grep -qE '^bench: qp_solve ' <<<"$bench" \
   && grep -q 'ticks=1899 non_ok_steps=0 status=ok' <<<"$bench"; then
  ok "fw-robot --bench: per-component p50/p99/max over 1899 ticks (100 warm-up)"
else bad "fw-robot --bench" "$bench"; fi
if "$robot" --bench "$out/missing.rec" --no-rt > /dev/null 2>&1; then bad "--bench with a missing recording should fail"
else ok "--bench with a missing recording exits non-zero"; fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
