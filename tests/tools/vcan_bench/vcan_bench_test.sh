#!/usr/bin/env bash
# vcan_bench_test.sh: the vcan bench inside `make test` (the same run as `make vcan-bench`; it
# prints its checks and ends with "N passed, M failed").
exec "$(dirname "$0")/../../../tools/vcan_bench/vcan_bench.sh"
