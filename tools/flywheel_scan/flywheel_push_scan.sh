#!/usr/bin/env bash
# flywheel_push_scan.sh: `make flywheel-scan`: the largest 0.1 s pelvis push recovered standing on
# one foot (sim --scenario one_foot, push at t = 6.5 s, 1 s into single support) per direction,
# with --middle off and --middle flywheel, by bisection on the force (N) between 0 and --max.
# Recovered, on one foot: sim's verdict "result: standing" after 9 s, the free (right) foot never
# touched the ground after the push (F/T normal force <= 50 N) and at the end the CoM is within
# 3 cm of the stance sole horizontally and the pelvis pitch and roll within 0.1 rad.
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
log=$(mktemp /tmp/flywheel_scan.XXXXXX.csv)
trap 'rm -f "$log"' EXIT
recovered() {  # mode fx fy
  "$sim" --scenario one_foot --duration 9 --seed 3 --quiet --middle "$1" --log "$log" \
    --push "t=6.5,body=pelvis,fx=$2,fy=$3,fz=0,dur=0.1" 2>&1 | grep -q "result: standing" || return 1
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    $c["t"] >= 6.5 && $c["r_foot_fz"] > 50 { touched = 1 }
    { w = $c["base_qw"]; x = $c["base_qx"]; y = $c["base_qy"]; z = $c["base_qz"];
      roll = atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)); pitch = 2 * (w * y - z * x);
      dx = $c["com_x"] - $c["l_sole_x"]; dy = $c["com_y"] - $c["l_sole_y"] }
    END { exit !(!touched && dx * dx + dy * dy < 0.03 * 0.03 && pitch * pitch < 0.01 && roll * roll < 0.01) }' "$log"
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
