#!/usr/bin/env bash
# run_tests.sh: runs every test binary and script, prints a summary and "N passed, M failed".
#
#   run_tests.sh [--runner "CMD"] [--gtest BIN]... [--script FILE]...
# GoogleTest binaries count one per test case; a script counts as the "N passed, M failed"
# line it prints last, or as one test passed/failed by its exit code when it prints none.
# Output of a test is shown in full only when it fails. Exit status 1 when anything failed.
set -u
runner=""
items=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runner) runner=$2; shift 2 ;;
    --gtest|--script) items+=("$1 $2"); shift 2 ;;
    *) echo "run_tests: unknown argument $1" >&2; exit 2 ;;
  esac
done

total_pass=0; total_fail=0
log=$(mktemp); trap 'rm -f "$log"' EXIT
for item in "${items[@]}"; do
  kind=${item%% *}; path=${item#* }
  start=$EPOCHREALTIME
  if [[ $kind == --gtest ]]; then
    # shellcheck disable=SC2086
    $runner "$path" --gtest_brief=1 >"$log" 2>&1; rc=$?
    pass=$(grep -E '^\[  PASSED  \] [0-9]+ test' "$log" | grep -oE '[0-9]+' | head -1)
    fail=$(grep -E '^\[  FAILED  \] [0-9]+ test' "$log" | grep -oE '[0-9]+' | head -1)
    pass=${pass:-0}; fail=${fail:-0}
    if [[ $rc -ne 0 && $fail -eq 0 ]]; then fail=1; fi   # crashed or failed to start
  else
    "$path" >"$log" 2>&1; rc=$?
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$log" | tail -1)
    if [[ -n $line ]]; then
      pass=${line%% passed*}; fail=${line#*, }; fail=${fail%% failed}
      if [[ $rc -ne 0 && $fail -eq 0 ]]; then fail=1; fi
    elif [[ $rc -eq 0 ]]; then pass=1; fail=0
    else pass=0; fail=1
    fi
  fi
  secs=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN {printf "%.1f", b - a}')
  if [[ $fail -eq 0 ]]; then
    printf '  PASS  %-55s %4d passed  (%ss)\n' "$path" "$pass" "$secs"
  else
    printf '  FAIL  %-55s %4d passed, %d failed (exit %d)\n' "$path" "$pass" "$fail" "$rc"
    sed 's/^/        | /' "$log"
  fi
  total_pass=$((total_pass + pass)); total_fail=$((total_fail + fail))
done
echo "$total_pass passed, $total_fail failed"
[[ $total_fail -eq 0 ]]
