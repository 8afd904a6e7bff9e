#!/usr/bin/env bash
# plot_model_error_test.sh: a short modelling-error run (sim --model-error-comp on) makes a log
# with the me_* columns whose Fig. 6.3 style figure the plot tool draws as a PNG; a sim log
# without them is rejected with a message naming the missing columns.
set -u
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }
dir=$BUILD/tests/plot_model_error
rm -rf "$dir"; mkdir -p "$dir"

"$BUILD/bin/sim" --quiet --scenario stand --duration 3 --force-comp off --mass-add l_hand=1.75 \
  --model-error-comp on --model-error-comp-start 2.5 --log "$dir/run.csv" >"$dir/sim.txt"
report $? "sim writes a log with the estimate"
head -1 "$dir/run.csv" | grep -q ',me_fz,' ; report $? "the log has the me_fz column"
out=$("$PYTHON" tools/plot/plot_model_error.py "$dir/run.csv" --reference "$dir/run.csv" --start 2.5 --out "$dir/fig.png"); rc=$?
report $rc "plot tool runs"
[[ -s $dir/fig.png && $(head -c 8 "$dir/fig.png" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]]
report $? "fig.png is a PNG"
"$BUILD/bin/sim" --quiet --scenario stand --duration 0.2 --log "$dir/plain.csv" >/dev/null
msg=$("$PYTHON" tools/plot/plot_model_error.py "$dir/plain.csv" 2>&1); rc=$?
[[ $rc -ne 0 && $msg == *"missing columns"*"me_fx"* ]]; report $? "a log without the estimate is rejected by name"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
