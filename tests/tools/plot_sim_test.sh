#!/usr/bin/env bash
# plot_sim_test.sh: a short sim run with a push makes a log whose standard figures the plot tool
# draws as valid PNG files; a file that is not a sim log is rejected with a clear message.
set -u
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }
dir=$BUILD/tests/plot_sim
rm -rf "$dir"; mkdir -p "$dir"

"$BUILD/bin/sim" --quiet --duration 1.5 --push t=0.8,body=pelvis,fy=150,dur=0.1 --log "$dir/run.csv" >"$dir/sim.txt"
report $? "sim writes a log"
out=$("$PYTHON" tools/plot/plot_sim.py "$dir/run.csv" --out "$dir/png"); rc=$?
report $rc "plot tool runs"
for f in run_com_cop.png run_footprints.png run_joints.png; do
  [[ -s $dir/png/$f && $(head -c 8 "$dir/png/$f" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]
  report $? "$f is a PNG"
done
printf 'a,b\n1,2\n' > "$dir/bad.csv"
msg=$("$PYTHON" tools/plot/plot_sim.py "$dir/bad.csv" 2>&1); rc=$?
[[ $rc -ne 0 && $msg == *"missing columns"* ]]; report $? "a non-sim CSV is rejected by name"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
