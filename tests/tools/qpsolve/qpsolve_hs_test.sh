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
# expect RC STATUS|- MESSAGE FILE ARGS...: exit status, the status= field (- for none), a stderr part.
expect() {
  local want_rc=$1 want_status=$2 want_msg=$3; shift 3
  local out err rc
  out=$($run "$bin" "$@" 2>"$tmp/err"); rc=$?; err=$(cat "$tmp/err")
  local status; status=$(grep -oE 'status=[a-z_]+' <<<"$out" | cut -d= -f2)
  if [[ $rc -ne $want_rc || ( $want_status != - && $status != "$want_status" ) || $err != *"$want_msg"* ]]; then
    bad "qpsolve $*: rc=$rc status=$status err=$err (want $want_rc $want_status '$want_msg')"
  else ok; fi
}
# Issue 17 item 12. A Q indefinite by -2e-8 (the true minimum is -1 at x2 = +-1e4): the automatic
# regularisation reported status=ok objective=0 at the saddle point.
printf 'NAME NC\nROWS\n N OBJ\nCOLUMNS\n    X1 OBJ 0\n    X2 OBJ 0\nBOUNDS\n FR BND X1\n LO BND X2 -1e4\n UP BND X2 1e4\nQUADOBJ\n    X1 X1 2\n    X2 X2 -2e-8\nENDATA\n' > "$tmp/nc.qps"
expect 1 not_convex "Q is indefinite (smallest eigenvalue -2e-08, mostly along X2" "$tmp/nc.qps" --repeat 1
# HS21 with -2 x2^2 and --reg 10: status=ok objective=-99.96 (the minimum is -2599.96).
sed 's/X2        X2               2.0/X2        X2              -2.0/' "$here/hs/hs21.qps" > "$tmp/nc21.qps"
expect 1 not_convex "Q is indefinite" "$tmp/nc21.qps" --reg 10 --repeat 1
# An unbounded LP reported iteration_limit objective=0.
printf 'NAME U\nROWS\n N OBJ\nCOLUMNS\n    X1 OBJ 1.0\nBOUNDS\n FR BND X1\nENDATA\n' > "$tmp/unb.qps"
expect 1 unbounded "the objective has no lower bound" "$tmp/unb.qps" --repeat 1
# A semi-definite bounded problem still solves (x1 + x2 >= 1, min x2^2 / 2 + x1: x = (0, 1)).
printf 'NAME S\nROWS\n N OBJ\n G C1\nCOLUMNS\n    X1 OBJ 1.0\n    X1 C1 1.0\n    X2 C1 1.0\nRHS\n    RHS C1 1.0\nQUADOBJ\n    X2 X2 1.0\nENDATA\n' > "$tmp/semi.qps"
expect 0 ok "" "$tmp/semi.qps" --repeat 1
# The duplicated COLUMNS entry (summed to 2x >= 1: objective 0.25 instead of 1).
printf 'NAME D\nROWS\n N OBJ\n G C1\nCOLUMNS\n    X1 C1 1.0\n    X1 C1 1.0\nRHS\n    RHS C1 1.0\nBOUNDS\n FR BND X1\nQUADOBJ\n    X1 X1 2.0\nENDATA\n' > "$tmp/d.qps"
expect 2 - "d.qps:7: COLUMNS entry (X1, C1) given twice" "$tmp/d.qps"
# Option values that were ignored: --repeat abc, --reg nan, --reg -1.
expect 2 - "--repeat: 'abc' is not a whole number" "$here/hs/hs21.qps" --repeat abc
expect 2 - "--repeat: '-5' is outside [1, 100000]" "$here/hs/hs21.qps" --repeat -5
expect 2 - "--reg: 'nan' is not a finite number" "$here/hs/hs21.qps" --reg nan
expect 2 - "--reg: '-1' is outside" "$here/hs/hs21.qps" --reg -1
# Issue 17 item 14: a directory said "missing ENDATA"; binary bytes were echoed as a section name.
expect 2 - "hs: a directory, not a QPS file" "$here/hs"
head -c 2048 /dev/urandom | tr '\n' x > "$tmp/bin.qps"
expect 2 - "not a QPS text file" "$tmp/bin.qps"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
