#!/usr/bin/env bash
# sweep_parallel_test.sh: a tiny sweep through GNU parallel end to end (tools/sweep/sweep.py):
# the standing push-map spec on 2 directions x 2 impulses; --limit; a run killed halfway and
# started again finishes only the missing jobs; failed, timed-out and result-less jobs are
# listed with their commands; a job's result is a pure function of its line; and the sweep's
# numbers are push_sweep's (the single-process sweep). Prints "N passed, M failed".
set -u
cd "$(dirname "$0")/../../.."
BUILD=${BUILD:-build/host}
SWEEP=(/usr/bin/python3 tools/sweep/sweep.py)
T=$BUILD/test-sweep
rm -rf "$T" && mkdir -p "$T"
pass=0; fail=0
check() {  # check "what" command...
  local what=$1; shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $what"; fi
}
results() { ls "$1"/jobs/*/result.kv 2>/dev/null | wc -l; }

# The example's command on a 2 x 2 grid: front and left, 40 and 80 N s.
sed -e 's/^axis direction_deg .*/axis direction_deg = list 0 90/' -e 's/^axis impulse_Ns .*/axis impulse_Ns = list 40 80/' \
  tools/sweep/examples/push_map_stand.sweep >"$T/tiny.sweep"
OUT=$T/tiny

"${SWEEP[@]}" run "$T/tiny.sweep" --out "$OUT" --jobs 2 --limit 1 >"$T/run1.txt" 2>&1
check "--limit 1 ran one job ($(cat "$T/run1.txt"))" test "$(results "$OUT")" -eq 1
check "the first run said what it runs" grep -q '4 jobs, 0 already done, running 1 with GNU parallel' "$T/run1.txt"
check "jobs.tsv has the header and 4 jobs" test "$(wc -l <"$OUT/jobs.tsv")" -eq 5

# Kill a serial run (the whole process group, as Ctrl-C or a scheduler would) once it finished
# one more job; the job running then dies with it and leaves no result.
setsid "${SWEEP[@]}" run "$T/tiny.sweep" --out "$OUT" --jobs 1 >"$T/run2.txt" 2>&1 &
pid=$!
for _ in $(seq 600); do [[ $(results "$OUT") -ge 2 ]] && break; sleep 0.1; done
kill -TERM -- "-$pid" 2>/dev/null
wait "$pid" 2>/dev/null
done_after_kill=$(results "$OUT")
check "the killed run left 2 or 3 results, not all 4 (got $done_after_kill)" test "$done_after_kill" -ge 2 -a "$done_after_kill" -le 3
check "no half-written result" test -z "$(ls "$OUT"/jobs/*/*.tmp.* 2>/dev/null)"
missing=$((4 - done_after_kill))
"${SWEEP[@]}" run "$T/tiny.sweep" --out "$OUT" --jobs 2 >"$T/run3.txt" 2>&1
rc=$?
check "the rerun exits 0 ($(tail -1 "$T/run3.txt"))" test $rc -eq 0
check "the rerun ran only the $missing missing jobs" grep -q "4 jobs, $done_after_kill already done, running $missing with" "$T/run3.txt"
last_log=$(ls "$OUT"/joblog-*.tsv | sort -t- -k2 -n | tail -1)
check "the rerun's joblog holds $missing jobs" test "$(($(wc -l <"$last_log") - 1))" -eq "$missing"
check "all 4 results exist" test "$(results "$OUT")" -eq 4

"${SWEEP[@]}" aggregate "$OUT" >"$T/agg.txt" 2>&1
check "aggregate wrote results.csv with 4 rows" test "$(wc -l <"$OUT/results.csv")" -eq 5
check "aggregate wrote the polar push map" test -s "$OUT/push_map.png"

# Same numbers as the single-process sweep: push_sweep tries 80 and 40 N s to the left (one direction: test time).
/usr/bin/python3 tools/sweep/compare_push_sweep.py "$OUT" --directions left --max 80 --resolution 40 >"$T/compare.txt" 2>&1
check "push_sweep and the sweep agree ($(tail -1 "$T/compare.txt"))" grep -q '^compare_push_sweep: 3 same, 0 different$' "$T/compare.txt"

# A job is a pure function of its line: running job 0 again gives the same result bytes (but
# the wall and CPU times).
strip() { tr ' ' '\n' <"$1" | grep -vE '^(wall_s|cpu_s|job_wall_s)='; }
strip "$OUT/jobs/0/result.kv" >"$T/first.kv"
"${SWEEP[@]}" job "$OUT" 0 >/dev/null 2>&1
strip "$OUT/jobs/0/result.kv" >"$T/again.kv"
check "job 0 run twice gives the same result" cmp -s "$T/first.kv" "$T/again.kv"

# Failures: exit status without a result line, the time limit; an exit status with a result
# line (a run that fell) is a result.
cat >"$T/fail.sweep" <<'SPEC'
name = failures
command = /bin/sh -c 'sleep {s}; test {rc} = 4 || echo sim-kv: s={s} rc={rc}; exit {rc}'
timeout_s = 1
axis s = list 0 5
axis rc = list 0 3 4
SPEC
"${SWEEP[@]}" run "$T/fail.sweep" --out "$T/fail" --jobs 2 >"$T/fail.txt" 2>&1
rc=$?
check "a run with failed jobs exits 1" test $rc -eq 1
check "the run reports 2 done, 4 failed" grep -q '2 of 6 jobs done, 4 failed, 0 not run' "$T/fail.txt"
check "a failed job is listed with its command" grep -q "sleep 0; test 4 = 4 || echo" "$T/fail.txt"
"${SWEEP[@]}" aggregate "$T/fail" >/dev/null 2>&1
check "failed.txt lists 3 timeouts" test "$(grep -c 'timed out after 1 s' "$T/fail/failed.txt")" -eq 3
check "failed.txt lists the job without a result line" grep -qP '^2\texit status 4 and no "sim-kv:" line' "$T/fail/failed.txt"
check "exit 3 with a result line is a result" grep -q 'job_exit=3' "$T/fail/jobs/1/result.kv"

# Bad input names the input.
"${SWEEP[@]}" run "$T/nosuch.sweep" --out "$T/x" >"$T/bad.txt" 2>&1
check "a missing spec is named (exit 2)" test $? -eq 2 -a -n "$(grep 'nosuch.sweep: cannot read' "$T/bad.txt")"

echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
