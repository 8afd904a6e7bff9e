#!/usr/bin/env bash
# qpsolve_hs_test.sh: runs the qpsolve tool on the re-entered Hock-Schittkowski QPS files (cold and
# warm) and checks the published optimal objective (1e-6 relative, 1e-6 absolute at 0), the KKT
# residuals it prints (< 1e-8) and its error messages for bad and too large files.
set -u
here=$(cd "$(dirname "$0")" && pwd)
bin=${BUILD:-build/host}/bin/qpsolve
run=${RUNNER:-}
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# file  published objective (Hock & Schittkowski 1981; Maros & Meszaros 1999)
while read -r name expected; do
  for mode in --cold --warm; do
    # shellcheck disable=SC2086
    line=$($run "$bin" "$here/hs/$name.qps" $mode --kkt --repeat 3 2>&1); rc=$?
    echo "$name $mode: $line"
    if [[ $rc -ne 0 ]]; then bad "$name $mode exit $rc"; continue; fi
    if awk -v line="$line" -v want="$expected" 'BEGIN {
        n = split(line, f, " "); for (i = 1; i <= n; i++) { split(f[i], kv, "="); v[kv[1]] = kv[2] }
        if (v["status"] != "ok") exit 1
        err = v["objective"] - want; if (err < 0) err = -err
        scale = want < 0 ? -want : want; if (scale < 1) scale = 1
        if (err > 1e-6 * scale) exit 1
        if (v["stationarity"] + 0 > 1e-8 || v["primal"] + 0 > 1e-8 || v["dual"] + 0 > 1e-8 ||
            v["complementarity"] + 0 > 1e-8) exit 1
        if (!(v["iterations"] ~ /^[0-9]+$/) || !(v["time_us"] ~ /^[0-9.]+$/)) exit 1
        exit 0 }'; then ok; else bad "$name $mode: want objective $expected"; fi
  done
done <<'LIST'
hs21 -99.96
hs35 0.1111111
hs35mod 0.25
hs51 0
hs52 5.32664756
hs53 4.09302326
hs76 -4.68181818
hs118 664.820452
zecevic2 -4.125
LIST

tmp=$(mktemp -d "${TMPDIR:-/tmp}/qpsolve.XXXXXX"); trap 'rm -rf "$tmp"' EXIT
# A malformed file: the error names the file and line and the exit status is 2.
sed 's/^    X2        C1              -1.0$/    X2        C1              -1.0x/' "$here/hs/hs21.qps" > "$tmp/bad.qps"
msg=$($run "$bin" "$tmp/bad.qps" 2>&1); rc=$?
if [[ $rc -eq 2 && $msg == *"bad.qps:9: bad number '-1.0x'"* ]]; then ok; else bad "bad number: rc=$rc msg=$msg"; fi
# A problem beyond the tool's capacity (300 variables) is rejected, not truncated.
{ echo "NAME BIG"; echo "ROWS"; echo " N OBJ"; echo "COLUMNS"
  for i in $(seq 1 300); do echo "    X$i OBJ 1.0"; done
  echo "QUADOBJ"; for i in $(seq 1 300); do echo "    X$i X$i 1.0"; done; echo "ENDATA"; } > "$tmp/big.qps"
msg=$($run "$bin" "$tmp/big.qps" 2>&1); rc=$?
if [[ $rc -eq 2 && $msg == *"needs 300 variables"*"capacity is 256"* ]]; then ok; else bad "capacity: rc=$rc msg=$msg"; fi
# Missing file.
msg=$($run "$bin" "$tmp/none.qps" 2>&1); rc=$?
if [[ $rc -eq 2 && $msg == *"cannot open"* ]]; then ok; else bad "missing file: rc=$rc msg=$msg"; fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
