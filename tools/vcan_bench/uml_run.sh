#!/usr/bin/env bash
# uml_run.sh: boots the user-mode Linux kernel with CAN, creates vcan buses, runs one job in it.
#
#   uml_run.sh OUT_DIR VCAN_LIST JOB_SCRIPT [TIMEOUT_S]
# OUT_DIR (created, emptied) receives the job's files, guest.log, job.log, console.log and
# job.rc; VCAN_LIST is name:mtu[,name:mtu...]; JOB_SCRIPT runs inside with FW_OUT=/mnt/out and
# the checkout as working directory, and FW_PARAMS set to $VCAN_BENCH_PARAMS (a file the job
# may source; it must live outside OUT). Exit status: the job's (from job.rc), 124 on timeout,
# 125 when the kernel did not hand back a status.
set -u
out=$1; vcans=$2; job=$3; timeout_s=${4:-300}
root=$(cd "$(dirname "$0")/../.." && pwd)
case $out in /*) ;; *) out=$root/$out ;; esac
case $job in /*) ;; *) job=$root/$job ;; esac
kernel=$(command -v linux.uml || command -v linux || true)
if [[ -z $kernel ]]; then
  echo "uml_run: no user-mode Linux kernel (package user-mode-linux)" >&2; exit 125
fi
rm -rf "$out" && mkdir -p "$out"
# stdin from /dev/null and console 0 to our stdout, as in CI (DESIGN.md section 6).
timeout "$timeout_s" "$kernel" mem=256M rootfstype=hostfs rootflags=/ ro \
  init="$root/tools/vcan_bench/guest_init.sh" con=null con0=null,fd:1 \
  fwroot="$root" fwout="$out" fwvcan="$vcans" fwjob="$job" fwparams="${VCAN_BENCH_PARAMS:-}" </dev/null >"$out/console.log" 2>&1
krc=$?
if [[ $krc -eq 124 ]]; then
  echo "uml_run: the bench kernel timed out after ${timeout_s}s" >&2; exit 124
fi
if [[ ! -s $out/job.rc ]]; then
  echo "uml_run: the job left no status (see $out/console.log, $out/guest.log)" >&2; exit 125
fi
exit "$(cat "$out/job.rc")"
