#!/usr/bin/env bash
# fw_state_link_test.sh: the .fw_state linker fragment (ld/fw_state.ld) on the current toolchain:
# gathers the state slots after .bss as one NOBITS, page-aligned section with per-component
# symbols; fails the link naming the budget (total and per component) when the state outgrows
# it; refuses non-zero initialisers at compile time; and fw-robot's state objects are inside it.
set -u
out=$BUILD/ld_test; mkdir -p "$out"
pass=0; fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; [[ -n ${2:-} ]] && echo "$2"; }
READELF=${CROSS}readelf
flags="$CPPFLAGS -std=c++20 -O2 -ffp-contract=off -fno-exceptions -fno-rtti"
fixture=tests/ld/fixtures/state_program.cc

# 1. Links; the section is NOBITS, right after .bss, page aligned, symbols ordered.
# shellcheck disable=SC2086
if text=$($CXX $flags "$fixture" -o "$out/state" -Wl,-T,ld/fw_state.ld 2>&1); then ok "fixture links"; else bad "fixture links" "$text"; fi
sec=$($READELF -SW "$out/state" | grep -E ' \.fw_state ')
if grep -q NOBITS <<<"$sec"; then ok ".fw_state is NOBITS"; else bad ".fw_state is NOBITS" "$sec"; fi
order=$($READELF -SW "$out/state" | awk '$2 ~ /^\./ {print $2} $3 ~ /^\./ {print $3}' | grep -E '^\.(bss|fw_state)$' | tr '\n' ' ')
if [[ $order == ".bss .fw_state " ]]; then ok ".fw_state follows .bss"; else bad ".fw_state follows .bss" "$order"; fi
sym() { $NM "$out/state" | awk -v s="$1" '$3 == s {print $1}'; }
sz() { $NM -S "$out/state" | awk -v s="$1" '$4 == s || $4 ~ s {print $2; exit}'; }
start=$((16#$(sym __fw_state_start))); end=$((16#$(sym __fw_state_end)))
page=$($READELF -SW "$out/state" | grep -E ' \.fw_state ' | awk '{print $NF}')
if (( start % page == 0 && end % page == 0 && end > start && page >= 4096 )); then ok "start and end aligned to $page bytes"
else bad "start/end alignment" "start=$start end=$end align=$page"; fi
cs=$((16#$(sym __fw_state_controller_start))); ce=$((16#$(sym __fw_state_controller_end)))
qs=$((16#$(sym __fw_state_qp_start))); qe=$((16#$(sym __fw_state_qp_end)))
bs=$((16#$(sym __fw_state_buffers_start))); be=$((16#$(sym __fw_state_buffers_end)))
ctl=$((16#$($NM "$out/state" | awk '$3 ~ /g_controller_slot/ {print $1}')))
qp=$((16#$($NM "$out/state" | awk '$3 ~ /g_qp_slot/ {print $1}')))
frames=$((16#$($NM "$out/state" | awk '$3 == "g_frames" {print $1}')))
qp_bytes=$((16#$($NM -S "$out/state" | awk '$4 ~ /g_qp_slot/ {print $2}')))
if (( start == cs && cs <= ctl && ctl < ce && ce <= qs && qs <= qp && qp < qe && qe <= bs && bs <= frames && frames < be && be <= end )); then
  ok "each object inside its component range, components in order"
else bad "component ranges" "start=$start ctl=[$cs,$ce) obj=$ctl qp=[$qs,$qe) obj=$qp buffers=[$bs,$be) obj=$frames end=$end"; fi
if (( qe - qs >= qp_bytes && qp_bytes >= 8000 )); then ok "qp range holds the $qp_bytes-byte workspace"; else bad "qp range size" "$((qe - qs)) vs $qp_bytes"; fi
# shellcheck disable=SC2086
if run=$($RUNNER "$out/state" 2>&1) && grep -q 'gain=2' <<<"$run"; then ok "the program runs and constructs its state in place"; else bad "program run" "$run"; fi

# 2. Budgets: the total and each component fail the link with a message naming them.
expect_link_failure() {  # NAME PATTERN LINK_FLAGS...
  local name=$1 pattern=$2; shift 2
  local text
  # shellcheck disable=SC2086
  if text=$($CXX $flags "$fixture" -o "$out/over" -Wl,-T,ld/fw_state.ld "$@" 2>&1); then
    bad "$name: the link should fail" "$text"
  elif grep -qF -- "$pattern" <<<"$text"; then ok "$name: link fails: $pattern"
  else bad "$name: wrong message" "$text"; fi
}
expect_link_failure "total over budget" "the controller's static state exceeds its budget" -Wl,--defsym=__fw_state_budget=4096
expect_link_failure "qp over budget" "component qp exceeds its budget" -DQP_DOUBLES=200000
expect_link_failure "controller over budget" "component controller exceeds its budget" -Wl,--defsym=__fw_state_budget_controller=64
# shellcheck disable=SC2086
if text=$($CXX $flags "$fixture" -DQP_DOUBLES=100000 -o "$out/under" -Wl,-T,ld/fw_state.ld 2>&1); then ok "800 kB qp workspace within the 1 MiB qp budget"
else bad "qp within budget" "$text"; fi

# 3. Non-zero initialisers in a state section do not compile.
# shellcheck disable=SC2086
if text=$($CXX $flags -c tests/ld/fixtures/nonzero_init.cc -o "$out/nonzero.o" 2>&1); then bad "non-zero initialiser rejected" "it compiled"
elif grep -q 'only zero initializers' <<<"$text"; then ok "non-zero initialiser rejected at compile time"
else bad "non-zero initialiser: unexpected error" "$text"; fi

# 4. fw-robot: its state objects lie inside its .fw_state section.
robot=$BUILD/bin/fw-robot
if [[ -x $robot ]]; then
  rs=$((16#$($NM "$robot" | awk '$3 == "__fw_state_start" {print $1}'))); re=$((16#$($NM "$robot" | awk '$3 == "__fw_state_end" {print $1}')))
  n=0; inside=0
  while read -r addr size name; do
    n=$((n + 1)); a=$((16#$addr)); s=$((16#$size))
    (( a >= rs && a + s <= re )) && inside=$((inside + 1))
  done < <($NM -S -C "$robot" | awk '$4 ~ /_slot$/ || $5 ~ /_slot$/ {print $1, $2, $NF}')
  if (( n >= 4 && inside == n )); then ok "fw-robot: $n state slots inside .fw_state"; else bad "fw-robot slots" "$inside of $n inside [$rs, $re)"; fi
else bad "fw-robot missing ($robot)"; fi
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
