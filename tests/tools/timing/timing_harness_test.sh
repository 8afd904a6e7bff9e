#!/usr/bin/env bash
# timing_harness_test.sh: the instruction-count harness of `make timing` on a short window (the
# full `make timing` takes minutes under callgrind and is not part of `make test`):
#   - two runs over the same recording and cases give identical per-tick counts and reports
#   - the committed budget passes; a tiny budget fails, exit 1, naming exactly the components
#     and counters over it
#   - forced caps (whole-body QP 1 change, DDP 1 iteration) where the QP needs more: every tick
#     and call completes (the QP's kIterationLimit ticks counted as non_ok, then the controller's
#     fallback), the worst iteration counts are the caps
set -u
out=$BUILD/timing_test; rm -rf "$out"; mkdir -p "$out"
sim=$BUILD/bin/sim; timing=$BUILD/bin/fw-timing
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [[ -n ${2:-} ]] && echo "$2"; }
command -v valgrind >/dev/null || { echo "valgrind missing"; echo "0 passed, 1 failed"; exit 1; }

# Standing balance, hand-over at 1.5 s, a lateral push of 800 N for 0.1 s at 1.55 s; counted
# ticks 1450..1649 (the end of start-up, the hand-over, the push).
"$sim" --quiet --seed 1 --scenario stand --duration 1.7 --push t=1.55,body=pelvis,fx=0,fy=800,fz=0,dur=0.1 \
  --record "$out/push.rec" > /dev/null || bad "sim --record"
# The one_foot scenario while the right foot unloads (from about 4.5 s the whole-body QP needs
# several active-set changes per tick; with the cap of 1 change it fails from tick 4526 and the
# controller falls back at 4529): counted ticks 4500..4599, for the forced caps.
"$sim" --quiet --seed 1 --scenario one_foot --duration 4.61 --record "$out/one_foot.rec" > /dev/null || bad "sim --record one_foot"
run() {  # run NAME RECORDING_SPEC [fw-timing args...]: report $out/NAME.txt, per tick $out/NAME.tick
  local name=$1 spec=$2; shift 2
  mkdir -p "$out/cg_$name"
  valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no --log-file="$out/$name.vg" \
    --callgrind-out-file="$out/cg_$name/cg.out" "$timing" --callgrind-out "$out/cg_$name/cg.out" \
    --recording "$spec" --ticks 200 --planner --planner-calls 2 \
    --per-tick "$out/$name.tick" "$@" > "$out/$name.txt" 2>&1
  local rc=$?
  rm -rf "$out/cg_$name"
  return $rc
}

run a "push=$out/push.rec@1450" --budget tools/timing/budget.txt; rc_a=$?
if [[ $rc_a -eq 0 ]] && grep -q '^timing: ok: every component within its budget' "$out/a.txt"; then
  ok "the committed budget passes on the window"
else bad "committed budget (exit $rc_a)" "$(tail -20 "$out/a.txt")"; fi
for c in tick estimator model_terms cost_assembly qp_solve joint_law behaviour planner middle_level; do
  if ! grep -qE "^$c +all +[0-9]+ +[0-9]+ +[0-9]+" "$out/a.txt"; then bad "component $c not measured" "$(cat "$out/a.txt")"; fi
done
if grep -qE '^qp_iterations +max [0-9]+' "$out/a.txt" && grep -qE '^ddp_iterations +max [0-9]+' "$out/a.txt" \
   && grep -qE '^middle_qp_iterations +max [0-9]+' "$out/a.txt"; then
  ok "every component and iteration counter measured"
else bad "iteration counters" "$(cat "$out/a.txt")"; fi

printf 'qp_solve 1000\nddp_iterations 1\n' > "$out/tiny_budget.txt"
run b "push=$out/push.rec@1450" --budget "$out/tiny_budget.txt"; rc_b=$?
fails=$(grep -c '^budget: FAIL' "$out/b.txt")
if [[ $rc_b -eq 1 ]] && grep -qE '^budget: FAIL qp_solve: max [0-9]+ at tick [0-9]+ exceeds the budget 1000' "$out/b.txt" \
   && grep -qE '^budget: FAIL ddp_iterations: max [0-9]+ .* exceeds the budget 1 ' "$out/b.txt" && [[ $fails -eq 2 ]] \
   && grep -q '^timing: FAIL: 2 budgets exceeded' "$out/b.txt"; then
  ok "a tiny budget fails (exit 1) naming qp_solve and ddp_iterations, nothing else"
else bad "tiny budget (exit $rc_b, $fails FAIL lines)" "$(tail -20 "$out/b.txt")"; fi

if cmp -s "$out/a.tick" "$out/b.tick" && [[ -s $out/a.tick ]] \
   && cmp -s <(sed -n '1,/^worst iteration/p' "$out/a.txt") <(sed -n '1,/^worst iteration/p' "$out/b.txt"); then
  ok "two runs: identical per-tick counts ($(wc -l < "$out/a.tick") lines) and reports"
else bad "two runs differ" "$(diff "$out/a.tick" "$out/b.tick" | head)"; fi

run c "one_foot=$out/one_foot.rec@4500" --budget "" --max-qp-iterations 1 --max-ddp-iterations 1; rc_c=$?
qp_max=$(grep -oE '^qp_iterations +max [0-9]+' "$out/c.txt" | grep -oE '[0-9]+$')
ddp_max=$(grep -oE '^ddp_iterations +max [0-9]+' "$out/c.txt" | grep -oE '[0-9]+$')
ticks=$(awk '$1 == "one_foot" { print $2 }' "$out/c.txt" | head -1)
non_ok=$(awk '$1 == "one_foot" { print $7 }' "$out/c.txt" | head -1)
if [[ $rc_c -eq 0 && $qp_max == 1 && $ddp_max == 1 && ${ticks:-0} -ge 100 && ${non_ok:-0} -gt 0 ]]; then
  ok "forced caps: $ticks ticks complete ($non_ok with kIterationLimit), worst QP 1 change, DDP 1 iteration"
else bad "forced caps (exit $rc_c, qp $qp_max, ddp $ddp_max, ticks $ticks, non_ok $non_ok)" "$(tail -30 "$out/c.txt")"; fi
echo "$pass passed, $fail failed"
