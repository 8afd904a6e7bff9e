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
# The build's robot header is what the generator makes from the ROBOT the build recorded.
build=${BUILD:-build/host}
if [[ -f "$root/$build/gen/robot_choice.txt" ]]; then
  "$gen" --urdf "$(cat "$root/$build/gen/robot_choice.txt")" --out "$tmp/robot.h" --default-alias
  if cmp -s "$tmp/robot.h" "$root/$build/gen/robot_model.h"; then ok; else bad "$build/gen/robot_model.h is stale"; fi
fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
