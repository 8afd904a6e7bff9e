#!/usr/bin/env bash
# model_gen_test.sh: the generator's error messages, its output for small trees, reproducibility.
#
# Runs build/host/bin/model-gen (a host tool in every toolchain) on the fixtures next to this
# script. Each rejected description must exit 1 and name the offending element; valid ones must
# produce the expected counts; regeneration must be byte-identical and must not touch an
# unchanged header. Prints "N passed, M failed".
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
gen="$root/build/host/bin/model-gen"
fx="$here/fixtures"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# rejects FIXTURE SUBSTRING...: exit status 1 and every substring in the message.
rejects() {
  local f=$1; shift
  local err; err=$("$gen" --urdf "$fx/$f" --out "$tmp/out.h" 2>&1 >/dev/null); local rc=$?
  if [[ $rc -ne 1 ]]; then bad "$f: exit $rc, expected 1 ($err)"; return; fi
  if [[ -e "$tmp/out.h" ]]; then bad "$f: wrote a header although rejected"; rm -f "$tmp/out.h"; return; fi
  for s in "$@"; do
    if [[ $err != *"$s"* ]]; then bad "$f: message lacks '$s': $err"; return; fi
  done
  ok
}
rejects mimic.urdf "joint 'knee'" "mimic"
rejects closed_loop.urdf "closed loop" "link 'lower'" "'knee'" "'strut'"
rejects cycle.urdf "closed loop" "joint 'ab'" "cycle"
rejects missing_inertial.urdf "link 'upper'" "no <inertial>"
rejects non_pd_inertia.urdf "link 'upper'" "not positive definite"
rejects two_roots.urdf "more than one root" "'base'" "'stray'"
rejects floating_inside.urdf "joint 'knee'" "floating"
rejects planar.urdf "joint 'hip'" "planar"
rejects bad_capsule.urdf "collision 'upper_capsule'" "not a <cylinder>"
rejects bad_xml.urdf "XML error" "line"

# expect HEADER PATTERN: the generated header contains the line pattern (grep -E).
expect() {
  if grep -qE "$2" "$1"; then ok; else bad "$(basename "$1"): no line matching '$2'"; fi
}
if "$gen" --urdf "$fx/valid.urdf" --out "$tmp/valid.h" --namespace fixture_valid; then
  ok
  expect "$tmp/valid.h" 'kNumJoints = 2;'
  expect "$tmp/valid.h" 'kNumBodies = 3;'
  expect "$tmp/valid.h" 'kNumFrames = 4;'
  expect "$tmp/valid.h" '^namespace fw::robot::fixture_valid \{'
  expect "$tmp/valid.h" '\{"tip", 2, .*false\},'
else bad "valid.urdf rejected"; fi
if "$gen" --urdf "$fx/world_floating.urdf" --out "$tmp/world.h"; then
  ok
  expect "$tmp/world.h" 'kNumJoints = 1;'
  expect "$tmp/world.h" '\{"base", -1, '
  expect "$tmp/world.h" 'JointType::kContinuous'
  if grep -q '"world"' "$tmp/world.h"; then bad "world placeholder kept as a frame"; else ok; fi
else bad "world_floating.urdf rejected"; fi

# Reproducibility: two runs give the same bytes; a third run leaves the file untouched.
for urdf in "$root/firmware/robot/atlas_v5.urdf" "$root/tests/firmware/model/data/h2.urdf"; do
  name=$(basename "$urdf" .urdf)
  "$gen" --urdf "$urdf" --out "$tmp/$name.1.h" && "$gen" --urdf "$urdf" --out "$tmp/$name.2.h"
  if cmp -s "$tmp/$name.1.h" "$tmp/$name.2.h"; then ok; else bad "$name: regeneration differs"; fi
  mkdir -p "$tmp/elsewhere" && cp "$urdf" "$tmp/elsewhere/"
  "$gen" --urdf "$tmp/elsewhere/$name.urdf" --out "$tmp/$name.3.h"
  if cmp -s "$tmp/$name.1.h" "$tmp/$name.3.h"; then ok; else bad "$name: output depends on the URDF's folder"; fi
  touch -d '2000-01-01' "$tmp/$name.1.h"
  before=$(stat -c %Y "$tmp/$name.1.h")
  "$gen" --urdf "$urdf" --out "$tmp/$name.1.h"
  if [[ $(stat -c %Y "$tmp/$name.1.h") == "$before" ]]; then ok; else bad "$name: unchanged header rewritten"; fi
done
# Issue 17 items 10, 11 and 14. chain N: a serial chain of N revolute joints.
chain() {
  echo '<?xml version="1.0"?><robot name="chain">'
  for i in $(seq 0 "$1"); do
    echo "<link name=\"l$i\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>"
  done
  for i in $(seq 1 "$1"); do
    echo "<joint name=\"j$i\" type=\"revolute\"><parent link=\"l$((i - 1))\"/><child link=\"l$i\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"5\"/></joint>"
  done
  echo '</robot>'
}
# expect_error RC FILE SUBSTRING [ARGS...]: model-gen exits RC, names SUBSTRING, writes nothing.
expect_error() {
  local want=$1 f=$2 text=$3; shift 3
  local err; err=$("$gen" --urdf "$f" --out "$tmp/err.h" "$@" 2>&1 >/dev/null); local rc=$?
  if [[ $rc -ne $want ]]; then bad "$(basename "$f") $*: exit $rc, expected $want ($err)"; rm -f "$tmp/err.h"; return; fi
  if [[ -e "$tmp/err.h" ]]; then bad "$(basename "$f"): wrote a header although rejected"; rm -f "$tmp/err.h"; return; fi
  if [[ $err != *"$text"* ]]; then bad "$(basename "$f") $*: message lacks '$text': $err"; return; fi
  ok
}
chain 40 > "$tmp/chain40.urdf"; chain 41 > "$tmp/chain41.urdf"; chain 199 > "$tmp/chain199.urdf"
if "$gen" --urdf "$tmp/chain40.urdf" --out "$tmp/chain40.h"; then ok; else bad "40 joints (at capacity) rejected"; fi
expect_error 1 "$tmp/chain41.urdf" "robot 'chain' has 41 moving joints; the firmware holds at most 40"
expect_error 1 "$tmp/chain199.urdf" "has 199 moving joints"
# A newline in a joint or link name went raw into a string literal and a // comment.
sed 's/name="knee"/name="kn\&#10;ee"/' "$fx/valid.urdf" > "$tmp/nl_joint.urdf"
expect_error 1 "$tmp/nl_joint.urdf" "joint 'kn\x0aee': the name holds a control character"
sed 's/"lower"/"low\&#10;er"/g' "$fx/valid.urdf" > "$tmp/nl_link.urdf"
expect_error 1 "$tmp/nl_link.urdf" "link 'low\x0aer': the name holds a control character"
sed 's/name="knee"/name="left knee"/' "$fx/valid.urdf" > "$tmp/blank.urdf"
expect_error 1 "$tmp/blank.urdf" "joint 'left knee': the name holds a blank"
# Quotes and backslashes are escaped, UTF-8 is kept: the header compiles.
sed -e 's/name="knee"/name="kn\&quot;e\\e"/' -e 's/name="hip"/name="бедро"/' "$fx/valid.urdf" > "$tmp/quote.urdf"
echo '#include "quote.h"' > "$tmp/quote.cc"
if "$gen" --urdf "$tmp/quote.urdf" --out "$tmp/quote.h" --namespace quoted && \
   g++ -std=c++20 -fsyntax-only -I"$tmp" -I"$root" "$tmp/quote.cc"; then ok; else bad "escaped names: header does not compile"; fi
# --namespace: a C++ identifier ('a b' gave 'namespace fw::robot::a b {').
expect_error 2 "$fx/valid.urdf" "--namespace 'a b' is not a C++ identifier" --namespace 'a b'
expect_error 2 "$fx/valid.urdf" "--namespace 'bad name;' is not a C++ identifier" --namespace 'bad name;'
expect_error 2 "$fx/valid.urdf" "--namespace '9lives' is not a C++ identifier" --namespace 9lives
expect_error 2 "$fx/valid.urdf" "--namespace 'class' is a C++ keyword" --namespace class
expect_error 2 "$fx/valid.urdf" "is reserved" --namespace a__b
# A directory, an empty and a binary file all said "XML error at line 0: Error document empty.".
expect_error 2 "$fx" "is a directory, not a URDF file"
: > "$tmp/empty.urdf"
expect_error 2 "$tmp/empty.urdf" "empty.urdf is empty"
{ head -c 100 "$fx/valid.urdf"; printf '\0\1\2'; } > "$tmp/bin.urdf"
expect_error 2 "$tmp/bin.urdf" "is not a text file (a NUL byte at offset 100)"
expect_error 2 "$fx/valid.urdf" "not expected: --bogus" --bogus
# The build's robot header is what the generator makes from the ROBOT the build recorded.
build=${BUILD:-build/host}
if [[ -f "$root/$build/gen/robot_choice.txt" ]]; then
  "$gen" --urdf "$(cat "$root/$build/gen/robot_choice.txt")" --out "$tmp/robot.h" --default-alias
  if cmp -s "$tmp/robot.h" "$root/$build/gen/robot_model.h"; then ok; else bad "$build/gen/robot_model.h is stale"; fi
fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
