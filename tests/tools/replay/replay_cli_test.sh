#!/usr/bin/env bash
# replay_cli_test.sh: fw-replay and fw-robot --bench with bad input (issue 17 items 8, 13): an
# --out that is the --in file is refused and the recording survives; a failed replay leaves an
# existing --out untouched (temporary file + rename); each header problem and a flipped bit are
# named; bad option values exit 2. Prints "N passed, M failed".
set -u
out=$BUILD/replay_cli_test; rm -rf "$out"; mkdir -p "$out"
sim=$BUILD/bin/sim; replay=$BUILD/bin/fw-replay; robot=$BUILD/bin/fw-robot
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [[ -n ${2:-} ]] && echo "$2"; }
# expect RC SUBSTRING CMD...: CMD exits RC and its stderr holds SUBSTRING.
expect() {
  local want=$1 text=$2; shift 2
  local err; err=$("$@" 2>&1 >/dev/null); local rc=$?
  if [[ $rc -ne $want ]]; then bad "$*: exit $rc, expected $want" "$err"; return; fi
  if [[ $err != *"$text"* ]]; then bad "$*: message lacks '$text'" "$err"; return; fi
  ok
}

"$sim" --quiet --scenario stand --duration 0.3 --record "$out/r.tick" > /dev/null || bad "sim --record"
cp "$out/r.tick" "$out/keep.tick"
expect 2 "--out $out/r.tick is the --in file: refusing to overwrite the recording" "$replay" --in "$out/r.tick" --out "$out/r.tick"
ln "$out/r.tick" "$out/link.tick"
expect 2 "is the --in file" "$replay" --in "$out/r.tick" --out "$out/./link.tick"
if cmp -s "$out/r.tick" "$out/keep.tick"; then ok; else bad "the recording was changed (it was truncated to 1351 bytes before)"; fi

# A complete replay, then one over a damaged copy into the same --out: the old output stays.
"$replay" --in "$out/r.tick" --out "$out/o.cmd" > "$out/replay.txt" || bad "replay"
cp "$out/o.cmd" "$out/o.keep"
# The record size from the number of records the replay read (the sim records from the start-up gate on).
n=$(grep -oE 'ticks=[0-9]+' "$out/replay.txt" | head -1 | cut -d= -f2)
size=$(stat -c %s "$out/r.tick"); rec=$(( (size - 128) / ${n:-1} ))
head -c $(( 128 + 200 * rec + 17 )) "$out/r.tick" > "$out/cut.tick"
expect 2 "bad record after tick 200: record 200: truncated" "$replay" --in "$out/cut.tick" --out "$out/o.cmd"
if cmp -s "$out/o.cmd" "$out/o.keep"; then ok; else bad "a failed replay overwrote the existing --out"; fi
if compgen -G "$out/o.cmd.tmp*" > /dev/null; then bad "temporary file left behind"; else ok; fi

# One flipped bit in record 100 (a torque in start-up went unnoticed before), and the header.
cp "$out/r.tick" "$out/flip.tick"
pos=$(( 128 + 100 * rec + 40 ))
byte=$(od -An -tu1 -j $pos -N1 "$out/flip.tick" | tr -d ' ')
printf "$(printf '\\%03o' $(( byte ^ 1 )))" | dd of="$out/flip.tick" bs=1 seek=$pos conv=notrunc 2>/dev/null
expect 2 "record 100: checksum mismatch" "$replay" --in "$out/flip.tick"
cp "$out/r.tick" "$out/v1.tick"; printf '\001\000\000\000' | dd of="$out/v1.tick" bs=1 seek=8 conv=notrunc 2>/dev/null
expect 2 "v1.tick: version 1; this build reads version 3" "$replay" --in "$out/v1.tick"
expect 5 "v1.tick: version 1; this build reads version 3" "$robot" --bench "$out/v1.tick" --no-rt
cp "$out/r.tick" "$out/src.tick"; printf 'X' | dd of="$out/src.tick" bs=1 seek=40 conv=notrunc 2>/dev/null
expect 2 "header checksum mismatch" "$replay" --in "$out/src.tick"
: > "$out/empty.tick"
expect 2 "0 bytes, shorter than the 128-byte header" "$replay" --in "$out/empty.tick"
expect 2 "File is actually a directory" "$replay" --in "$out"

# Option values that were ignored or read as 0 before.
expect 2 "--tolerance-abs: 'abc' is not a finite number" "$replay" --compare "$out/o.cmd" "$out/o.cmd" --tolerance-abs abc
expect 2 "--tolerance-abs: 'nan' is not a finite number" "$replay" --compare "$out/o.cmd" "$out/o.cmd" --tolerance-abs nan
expect 2 "--ticks: '-1' is outside" "$replay" --in "$out/r.tick" --ticks -1
expect 2 "--pace-us: '2000000' is outside [0, 1000000]" "$replay" --in "$out/r.tick" --pace-us 2000000
expect 2 "not expected: --bogus" "$replay" --bogus
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
