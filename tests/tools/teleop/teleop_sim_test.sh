#!/usr/bin/env bash
# teleop_sim_test.sh: fw-teleop drives the simulated robot over the operator channel (UDP
# loopback, the same channel as fw-robot's): wait for whole-body control, walk, stop (the robot
# finishes its step and stands), e-stop (damping in the same cycle, latched), then a walk command
# is refused; the sim's report counts the rejections by reason (a wrong key: bad_mac; another
# port: wrong_peer). The sim runs --realtime (12 s).
set -u
pass=0; fail=0
report() { if [[ $1 -eq 0 ]]; then pass=$((pass + 1)); echo "ok   $2"; else fail=$((fail + 1)); echo "FAIL $2"; fi; }
dir=$BUILD/tests/teleop_sim
rm -rf "$dir"; mkdir -p "$dir"
key=$dir/op.key; bad=$dir/wrong.key
/usr/bin/python3 -c 'import os; print(os.urandom(32).hex())' > "$key"; chmod 600 "$key"
/usr/bin/python3 -c 'import os; print(os.urandom(32).hex())' > "$bad"; chmod 600 "$bad"
read -r port peer stranger < <(/usr/bin/python3 -c '
import socket
s = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(3)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

"$BUILD/bin/sim" --scenario walk --duration 12 --realtime --quiet --operator-port "$port" --operator-peer-port "$peer" \
  --operator-key "$key" --operator-heartbeat-ms 1000 >"$dir/sim.txt" 2>"$dir/sim.err" &
sim_pid=$!
cat > "$dir/drive.txt" <<'SCRIPT'
until mode=balance 20
walk vx=0.3
until walk=walking 10
wait 2
stop
until walk=standing 15
estop
until channel=estop 5
walk vx=0.3
wait 0.3
SCRIPT
# Before the operator: a sender with the wrong key on the operator's port, and one with the
# right key on another port. Neither is taken, neither can read the robot's status.
"$BUILD/bin/fw-teleop" --key "$bad" --robot "127.0.0.1:$port" --bind "127.0.0.1:$peer" --hold 0.5 walk vx=1.0 \
  >"$dir/wrong_key.txt" 2>&1
"$BUILD/bin/fw-teleop" --key "$key" --robot "127.0.0.1:$port" --bind "127.0.0.1:$stranger" --hold 0.5 walk vx=1.0 \
  >"$dir/stranger.txt" 2>&1
"$BUILD/bin/fw-teleop" --key "$key" --robot "127.0.0.1:$port" --bind "127.0.0.1:$peer" --script "$dir/drive.txt" \
  --require-status >"$dir/teleop.txt" 2>"$dir/teleop.err"
rc=$?
report $rc "fw-teleop ran the script (exit $rc: $(tail -1 "$dir/teleop.err" 2>/dev/null))"
wait $sim_pid
t=$dir/teleop.txt
grep -Eq '^robot: walk_velocity seq=[0-9]+ accepted' "$t"; report $? "the walk command was accepted"
grep -Eq '^robot: stop seq=[0-9]+ accepted' "$t"; report $? "the stop command was accepted"
grep -Eq '^robot: estop seq=[0-9]+ accepted' "$t"; report $? "the e-stop was accepted"
grep -Eq '^robot: walk_velocity seq=[0-9]+ refused_locked' "$t"; report $? "walking after the e-stop was refused"
x=$(grep '^reached walk=standing' "$t" | sed -n 's/.*pelvis=(\([-0-9.]*\),.*/\1/p')
/usr/bin/python3 -c "import sys; sys.exit(0 if float('${x:-nan}') > 0.25 else 1)"
report $? "the robot walked forward before it stood (pelvis x ${x:-?} m > 0.25)"
grep -q 'channel=estop stop=estop' "$t"; report $? "the status stream shows the e-stop latch"
s=$dir/sim.txt
grep -q '^operator_state=estop$' "$s"; report $? "the sim ends with the e-stop latched"
est=$(sed -n 's/^operator_estop_cycle=//p' "$s")
damp=$(sed -n 's/.*damping for [0-9]* cycles from cycle \([0-9]*\).*/\1/p' "$s")
[[ -n $est && $est -gt 0 && $est == "$damp" ]]; report $? "damping began in the e-stop's cycle ($est, damping from ${damp:-?})"
grep -Eq '^operator_rejected_wrong_peer=[1-9]' "$s"; report $? "the other port's datagrams were dropped as wrong_peer"
grep -Eq '^operator_rejected_bad_mac=[1-9]' "$s"; report $? "the wrong key's datagrams were dropped as bad_mac"
for f in wrong_key stranger; do
  grep -q ' 0 statuses received' "$dir/$f.txt"; report $? "$f: no status could be read"
done
grep -q '^operator_rejected_old_sequence=0$' "$s"; report $? "no operator datagram was taken for a replay"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
