#!/usr/bin/env bash
# fuzz_test.sh: the short fuzz run of make test: 2,000 random and mutated inputs for each of
# fw-robot's configuration parser, the QPS reader and the tick-recording reader under ASan and
# UBSan (tests/fuzz/fuzz_inputs.cc); `make fuzz` runs 200,000 each. Prints "N passed, M failed".
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
exec "$root/build/host/fuzz/fuzz_inputs" --root "$root" --iterations "${FUZZ_TEST_ITERATIONS:-2000}" --seed 17
