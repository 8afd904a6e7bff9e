#!/usr/bin/env bash
# experiments_tool_test.sh: the experiments tool in --quick mode prints one PASS line per
# experiment and writes the three PNG plots (matplotlib through /usr/bin/python3).
set -u
bin=${BUILD:-build/host}/bin/experiments
out=${BUILD:-build/host}/experiments_tool_test
rm -rf "$out"
pass=0; fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else echo "FAIL: $1"; fail=$((fail + 1)); fi; }
log=$("$bin" --quick --out "$out" --plot tools/experiments/plot_experiments.py 2>&1); rc=$?
echo "$log"
check "tool exits 0" "[[ $rc -eq 0 ]]"
for name in walk_push basins flywheel_push; do
  check "$name summary PASS" "grep -qE '^experiment: $name result=PASS( [A-Za-z0-9_]+=[^ ]+)+$' <<<\"\$log\""
done
for png in walk_push basins flywheel_push; do
  check "$png.png written" "[[ -s $out/$png.png ]] && [[ \$(head -c 4 $out/$png.png | od -An -c | tr -d ' ') == '211PNG' ]]"
done
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
