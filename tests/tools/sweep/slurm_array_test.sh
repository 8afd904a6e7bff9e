#!/usr/bin/env bash
# slurm_array_test.sh: a small sweep as a Slurm job array on a one-node cluster started on this
# machine (tools/sweep/slurm_local.sh; as root): the array script of `sweep.py slurm` runs the
# standing push map on 2 directions x 2 impulses with the % throttle; its results are the local
# GNU parallel run's; a second `sweep.py slurm` submits only the jobs without a result.
# `make sweep-slurm-test`; prints "N passed, M failed" and the time it took.
set -u
cd "$(dirname "$0")/../../.."
BUILD=${BUILD:-build/host}
SWEEP=(/usr/bin/python3 tools/sweep/sweep.py)
T=$BUILD/test-sweep-slurm
STATE=$BUILD/slurm-local
start_s=$SECONDS
rm -rf "$T" && mkdir -p "$T"
pass=0; fail=0
check() {
  local what=$1; shift
  if "$@"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $what"; fi
}
results() { ls "$1"/jobs/*/result.kv 2>/dev/null | wc -l; }
# Waits for Slurm job $1 to leave the queue (at most $2 s); sbatch --wait needs accounting-free
# polling on old Slurm versions, so poll squeue.
wait_job() {
  local id=$1 limit=$2 t0=$SECONDS
  while [[ -n $(squeue -h -j "$id" 2>/dev/null) ]]; do
    ((SECONDS - t0 > limit)) && return 1
    sleep 1
  done
}

tools/sweep/slurm_local.sh start "$STATE" >"$T/start.txt" 2>&1
rc=$?
check "the one-node cluster started ($(tail -2 "$T/start.txt" | head -1))" test $rc -eq 0
[[ $rc -eq 0 ]] || { cat "$T/start.txt"; echo "$pass passed, $((fail)) failed"; exit 1; }
trap 'tools/sweep/slurm_local.sh stop "$STATE" >/dev/null 2>&1' EXIT
eval "$(tools/sweep/slurm_local.sh env "$STATE")"

sed -e 's/^axis direction_deg .*/axis direction_deg = list 0 90/' -e 's/^axis impulse_Ns .*/axis impulse_Ns = list 40 80/' \
  tools/sweep/examples/push_map_stand.sweep >"$T/tiny.sweep"
OUT=$T/slurm
"${SWEEP[@]}" slurm "$T/tiny.sweep" --out "$OUT" --throttle 2 >"$T/slurm.txt" 2>&1
check "sweep.py slurm wrote the array script" test -x "$OUT/sweep.sbatch"
check "the array covers the 4 jobs, 2 at a time" grep -q '^#SBATCH --array=0-3%2$' "$OUT/sweep.sbatch"
id=$(sbatch --parsable "$OUT/sweep.sbatch" 2>"$T/sbatch.txt")
check "sbatch took the script ($(cat "$T/sbatch.txt"))" test -n "$id"
check "Slurm applies the throttle" grep -q 'ArrayTaskThrottle=2' <(scontrol show job "$id" 2>&1)
check "Slurm applies the time limit" grep -q 'TimeLimit=00:03:00' <(scontrol show job "$id" 2>&1)
check "the array finished within 10 min" wait_job "$id" 600
check "the array wrote 4 results" test "$(results "$OUT")" -eq 4
check "each task wrote its Slurm output" test "$(ls "$OUT"/slurm/*.out 2>/dev/null | wc -l)" -eq 4
array_s=$((SECONDS - start_s))

# The same sweep through GNU parallel: the same numbers (but wall and CPU times).
"${SWEEP[@]}" run "$T/tiny.sweep" --out "$T/local" >/dev/null 2>&1
strip() { tr ' ' '\n' <"$1" | grep -vE '^(wall_s|cpu_s|job_wall_s)='; }
same=0
for i in 0 1 2 3; do
  cmp -s <(strip "$OUT/jobs/$i/result.kv") <(strip "$T/local/jobs/$i/result.kv") && same=$((same + 1))
done
check "Slurm and GNU parallel give the same results ($same of 4)" test $same -eq 4

# Resume: jobs 2 and 3 lost their results; the next array holds only them.
rm -f "$OUT/jobs/2/result.kv" "$OUT/jobs/3/result.kv"
"${SWEEP[@]}" slurm "$T/tiny.sweep" --out "$OUT" --throttle 2 >/dev/null 2>&1
check "the second array holds only the missing jobs" grep -q '^#SBATCH --array=2-3%2$' "$OUT/sweep.sbatch"
id=$(sbatch --parsable "$OUT/sweep.sbatch" 2>/dev/null)
check "the second array finished" wait_job "$id" 600
check "all 4 results again" test "$(results "$OUT")" -eq 4
"${SWEEP[@]}" aggregate "$OUT" >/dev/null 2>&1
check "aggregate of the Slurm run: 4 rows" test "$(wc -l <"$OUT/results.csv")" -eq 5

echo "slurm_array_test: cluster start to first array done ${array_s} s, all $((SECONDS - start_s)) s"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
