#!/usr/bin/env bash
# flywheel_push_scan.sh: `make flywheel-scan`: the largest 0.1 s pelvis push recovered standing on
# one foot (sim --scenario one_foot, push at t = 6.5 s, 1 s into single support) per direction,
# with --middle off and --middle flywheel, by bisection on the force (N) between 0 and --max.
# Recovered: sim's own verdict ("result: standing", pelvis up, no fall) after 9 s.
#   tools/flywheel_scan/flywheel_push_scan.sh [--max N] [--resolution N] [--modes "off flywheel"]
set -uo pipefail
cd "$(dirname "$0")/../.."
sim=${BUILD:-build/host}/bin/sim
max=1600; res=25; modes="off flywheel"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --max) max=$2; shift 2 ;;
    --resolution) res=$2; shift 2 ;;
    --modes) modes=$2; shift 2 ;;
    *) echo "flywheel_push_scan: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x $sim ]] || { echo "flywheel_push_scan: $sim missing (make build/host/bin/sim)" >&2; exit 2; }
recovered() {  # mode fx fy
  "$sim" --scenario one_foot --duration 9 --seed 3 --quiet --middle "$1" \
    --push "t=6.5,body=pelvis,fx=$2,fy=$3,fz=0,dur=0.1" 2>&1 | grep -q "result: standing"
}
printf "%-9s %-9s %s\n" direction middle "largest recovered force (N, 0.1 s) / impulse (N s)"
for dir in front back left right; do
  for m in $modes; do
    lo=0; hi=$max
    while (( hi - lo > res )); do
      mid=$(( (lo + hi) / 2 ))
      case $dir in front) fx=$mid fy=0 ;; back) fx=-$mid fy=0 ;; left) fx=0 fy=$mid ;; right) fx=0 fy=-$mid ;; esac
      if recovered "$m" "$fx" "$fy"; then lo=$mid; else hi=$mid; fi
      echo "  $dir $m ${mid} N: $( ((lo == mid)) && echo recovered || echo fell)" >&2
    done
    printf "%-9s %-9s %5d N  %5.1f N s\n" "$dir" "$m" "$lo" "$(echo "$lo * 0.1" | bc -l)"
  done
done
