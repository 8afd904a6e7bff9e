#!/usr/bin/env bash
# plot_walk_test.sh: a short walk makes a log whose walking figures (thesis Fig. 4.2 / 4.6 style)
# the plot tool draws as valid PNG files; a log without the walking columns is rejected by name.
set -u
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }
dir=$BUILD/tests/plot_walk
rm -rf "$dir"; mkdir -p "$dir"
"$BUILD/bin/sim" --quiet --scenario walk --walk-distance 0.6 --duration 5.5 --log "$dir/walk.csv" >"$dir/sim.txt"
report $? "sim writes a walking log"
"$PYTHON" tools/plot/plot_walk.py "$dir/walk.csv" --out "$dir/png" >/dev/null
report $? "plot tool runs"
for f in walk_walk_tracking.png walk_walk_ground.png; do
  [[ -s $dir/png/$f && $(head -c 8 "$dir/png/$f" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]
  report $? "$f is a PNG"
done
"$BUILD/bin/sim" --quiet --scenario stand --duration 0.2 --log "$dir/stand.csv" >/dev/null
msg=$("$PYTHON" tools/plot/plot_walk.py "$dir/stand.csv" 2>&1); rc=$?
[[ $rc -ne 0 && $msg == *"missing columns"* && $msg == *"walk_phase"* ]]; report $? "a non-walking log is rejected by name"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
