#!/usr/bin/env bash
# flywheel_plot.sh: `make flywheel-plot`: logs one forward 800 N x 0.1 s push on one foot with
# --middle off and flywheel and plots torso pitch, CoM and CoP (build/host/flywheel/push.png).
set -euo pipefail
cd "$(dirname "$0")/../.."
sim=${BUILD:-build/host}/bin/sim
out=${BUILD:-build/host}/flywheel
mkdir -p "$out"
for m in off flywheel; do
  "$sim" --scenario one_foot --duration 9.5 --seed 3 --quiet --middle $m --log "$out/push_$m.csv" \
    --push t=6.5,body=pelvis,fx=800,fy=0,fz=0,dur=0.1 | grep "result:"
done
/usr/bin/python3 tools/flywheel_scan/plot_flywheel_push.py "$out/push_off.csv" "$out/push_flywheel.csv" \
  --push-t 6.5 --out "$out/push.png"
