#!/usr/bin/env bash
# forbidden_symbols_selftest.sh: proves the forbidden-symbol check catches heap and throw objects.
# Builds the fixtures with the firmware flags of the current toolchain ($CXX, $FW_CXXFLAGS) and
# expects: allocating -> malloc and operator new named; throwing -> __cxa_throw; a virtual
# destructor -> operator delete; std::array::at -> std::__throw_out_of_range_fmt; clean -> pass.
set -u
out=$BUILD/discipline/selftest; mkdir -p "$out"
fixtures=tests/discipline/fixtures
check=tools/checks/forbidden_symbols.sh
list=ld/forbidden_symbols.txt
pass=0; fail=0

build() {  # build NAME EXTRA_FLAGS...
  local name=$1; shift
  # shellcheck disable=SC2086
  $CXX $FW_CXXFLAGS "$@" -c "$fixtures/$name.cc" -o "$out/$name.o"
}
expect() {  # expect NAME EXIT_CODE [PATTERN...]: run the check on NAME.o and compare
  local name=$1 want=$2; shift 2
  local text rc
  text=$("$check" "$list" "$out/$name.partial.o" "$out/$name.o" 2>&1); rc=$?
  local ok=1
  [[ $rc -eq $want ]] || ok=0
  for p in "$@"; do grep -qF -- "$p" <<<"$text" || ok=0; done
  if [[ $ok -eq 1 ]]; then pass=$((pass + 1)); echo "ok   $name (exit $rc)"
  else fail=$((fail + 1)); echo "FAIL $name: wanted exit $want and [$*], got exit $rc:"; echo "$text"; fi
}

build allocating && build throwing -fexceptions && build virtual_dtor && build stl_throw \
  && build clean || { echo "fixture build failed"; echo "0 passed, 1 failed"; exit 1; }
expect allocating 1 "allocating.cc references malloc" "operator new(unsigned long)"
expect throwing 1 "throwing.cc references __cxa_throw" "__cxa_allocate_exception"
expect virtual_dtor 1 "virtual_dtor.cc references operator delete"
expect stl_throw 1 "std::__throw_out_of_range_fmt"
expect clean 0 "no heap or exception references"
echo "$pass passed, $fail failed"
[[ $fail -eq 0 ]]
