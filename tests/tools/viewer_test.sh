#!/usr/bin/env bash
# viewer_test.sh: the replay file of a short sim run parses and its link poses, CoM, CoP and foot
# forces match the run's CSV log (through the URDF's kinematics in numpy); the CSV converter
# reproduces the log; the viewer page renders it in headless Chromium (tests/tools/viewer/page_test.py).
set -u
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }
dir=$BUILD/tests/viewer
rm -rf "$dir"; mkdir -p "$dir"
viewer=$(dirname "$BUILD")/host/viewer

"$BUILD/bin/sim" --quiet --scenario stand --duration 1 --push t=0.5,body=pelvis,fy=150,dur=0.1 \
  --log "$dir/run.csv" --replay-out "$dir/run.replay.json" >"$dir/sim.txt"
report $? "sim writes a log and a replay file"
grep -q "replay: $dir/run.replay.json (201 frames" "$dir/sim.txt"; report $? "sim names the replay file and its 201 frames"
# ODE's joints are soft constraints (ERP 0.2): its link poses leave the kinematic chain of the
# logged joint angles by up to 1.5 mm / 1.5 mrad in the 10 s default run, hence 3 mm / 3 mrad.
"$PYTHON" tools/viewer/check_replay.py "$dir/run.replay.json" "$dir/run.csv" --pos-tol 3e-3 --rot-tol 3e-3
report $? "replay frames match the log (link poses, CoM, CoP, foot forces)"
"$PYTHON" tools/viewer/csv_to_replay.py "$dir/run.csv" --out "$dir/converted.replay.json" >/dev/null
report $? "csv_to_replay converts the log"
"$PYTHON" tools/viewer/check_replay.py "$dir/converted.replay.json" "$dir/run.csv"
report $? "the converted replay matches the log to its rounding (0.5 mm, 1 mrad)"
msg=$("$BUILD/bin/sim" --quiet --duration 0.1 --log "$dir/same" --replay-out "$dir/same" 2>&1); rc=$?
[[ $rc -eq 2 && $msg == *"--replay-out names the same file"* ]]; report $? "--replay-out and --log on one file is refused"
msg=$("$BUILD/bin/sim" --quiet --duration 0.1 --replay-out "$dir/no/such/dir/x.json" 2>&1); rc=$?
[[ $rc -eq 1 && $msg == *"cannot write replay file $dir/no/such/dir/x.json"* ]]; report $? "an unwritable replay file is named"
msg=$("$PYTHON" tools/viewer/csv_to_replay.py "$dir/sim.txt" --out "$dir/x.json" 2>&1); rc=$?
[[ $rc -ne 0 && $msg == *"missing columns"* ]]; report $? "csv_to_replay refuses a file that is not a sim log"
msg=$("$PYTHON" tools/viewer/check_replay.py "$dir/run.replay.json" "$dir/run.csv" --pos-tol 1e-9 2>&1); rc=$?
[[ $rc -eq 1 && $msg == *"from the log's pose"* ]]; report $? "the checker finds differences below its rounding when asked to"

out=$("$PYTHON" tests/tools/viewer/page_test.py "$viewer" "$dir/run.replay.json" "$dir/page" 2>&1); rc=$?
echo "$out" | sed 's/^/  page: /'
p=$(echo "$out" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\1/p'); f=$(echo "$out" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\2/p')
if [[ -n $p && -n $f && $rc -eq 0 || -n $f && $f -gt 0 ]]; then pass=$((pass + p)); fail=$((fail + f)); else report 1 "page test ran"; fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
