#!/usr/bin/python3
# walk_push_grid.py: the Fig. 6.1 comparison on the full robot: a grid of 0.1 s pelvis pushes
# (impulse x direction x gait phase) while walking at 0.4 m/s, each run with the middle level
# off / placement / timing / all (placement + timing), judged by `sim --summary-kv` (outcome).
# Writes grid.csv, table.md (per strategy: recovered cases) and grid.png into --out.
import argparse
import concurrent.futures
import csv
import os
import subprocess
import sys

STRATEGIES = ["off", "placement", "timing", "all"]
IMPULSES_NS = [40, 60, 80, 100]
DIRECTIONS = {"+x": (1, 0), "-x": (-1, 0), "+y": (0, 1), "-y": (0, -1)}
# Push start times [s] in the unpushed --middle off walk (liftoff of the left foot 4.925 s,
# touchdown 5.575 s, next liftoff 5.725 s): early / mid / late single support, double support.
PHASES = {"early_ss": 5.0, "mid_ss": 5.25, "late_ss": 5.45, "double_support": 5.62}
DURATION_S = 0.1


def run_case(sim, strategy, impulse, direction, phase):
    ux, uy = DIRECTIONS[direction]
    force = impulse / DURATION_S
    push = "t=%g,body=pelvis,fx=%g,fy=%g,dur=%g" % (PHASES[phase], ux * force, uy * force, DURATION_S)
    cmd = [sim, "--scenario", "walk", "--walk-speed", "0.4", "--duration", "9", "--middle", strategy,
           "--push", push, "--summary-kv"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    kv = {}
    for line in out.stdout.splitlines() + out.stderr.splitlines():
        if line.startswith("sim-kv:"):
            for item in line[len("sim-kv:"):].split():
                k, _, v = item.partition("=")
                kv[k] = v
    if "outcome" not in kv:
        sys.exit("walk_push_grid: no sim-kv line from: %s\n%s" % (" ".join(cmd), out.stderr[-2000:]))
    return dict(strategy=strategy, impulse_Ns=impulse, direction=direction, phase=phase, push=push,
                outcome=kv["outcome"], walk_steps=kv.get("walk_steps", ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--sim", default="build/host/bin/sim")
    ap.add_argument("--out", default="build/walk_push_grid")
    ap.add_argument("-j", "--jobs", type=int, default=2)
    a = ap.parse_args()
    if not os.access(a.sim, os.X_OK):
        sys.exit("walk_push_grid: --sim %s is not an executable" % a.sim)
    os.makedirs(a.out, exist_ok=True)
    cases = [(s, m, d, p) for s in STRATEGIES for m in IMPULSES_NS for d in DIRECTIONS for p in PHASES]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = [ex.submit(run_case, a.sim, *c) for c in cases]
        for i, f in enumerate(concurrent.futures.as_completed(futs), 1):
            rows.append(f.result())
            print("\r%d/%d runs" % (i, len(cases)), end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    key = lambda r: (STRATEGIES.index(r["strategy"]), list(PHASES).index(r["phase"]), list(DIRECTIONS).index(r["direction"]), r["impulse_Ns"])
    rows.sort(key=key)
    with open(os.path.join(a.out, "grid.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    ok = {(r["strategy"], r["impulse_Ns"], r["direction"], r["phase"]): r["outcome"] != "fell" for r in rows}
    lines = ["| phase, direction | " + " | ".join("%s: %s N s" % (s, " ".join(str(m) for m in IMPULSES_NS)) for s in STRATEGIES) + " |",
             "|---|" + "---|" * len(STRATEGIES)]
    for p in PHASES:
        for d in DIRECTIONS:
            cells = [" ".join("w" if ok[(s, m, d, p)] else "F" for m in IMPULSES_NS) for s in STRATEGIES]
            lines.append("| %s %s | %s |" % (p, d, " | ".join(cells)))
    total = len(IMPULSES_NS) * len(DIRECTIONS) * len(PHASES)
    counts = {s: sum(ok[(s, m, d, p)] for m in IMPULSES_NS for d in DIRECTIONS for p in PHASES) for s in STRATEGIES}
    lines.append("")
    lines.append("recovered of %d: " % total + ", ".join("%s %d" % (s, counts[s]) for s in STRATEGIES))
    both = lambda s1, s2: sum(ok[(s1, *c)] and not ok[(s2, *c)] for c in
                               [(m, d, p) for m in IMPULSES_NS for d in DIRECTIONS for p in PHASES])
    lines.append("all recovers and placement does not: %d; placement recovers and all does not: %d; "
                 "all and not timing: %d; timing and not all: %d" %
                 (both("all", "placement"), both("placement", "all"), both("all", "timing"), both("timing", "all")))
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        print("walk_push_grid: matplotlib missing, no plot", file=sys.stderr)
        return
    fig, axes = plt.subplots(1, len(STRATEGIES), figsize=(14, 5), sharey=True)
    ylabels = ["%s %s" % (p, d) for p in PHASES for d in DIRECTIONS]
    for ax, s in zip(axes, STRATEGIES):
        img = np.array([[1.0 if ok[(s, m, d, p)] else 0.0 for m in IMPULSES_NS] for p in PHASES for d in DIRECTIONS])
        ax.imshow(img, cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
        ax.set_xticks(range(len(IMPULSES_NS)))
        ax.set_xticklabels([str(m) for m in IMPULSES_NS])
        ax.set_xlabel("impulse [N s]")
        ax.set_title("%s: %d/%d recovered" % (s, counts[s], total))
        ax.set_yticks(range(len(ylabels)))
        ax.set_yticklabels(ylabels)
    fig.suptitle("0.1 s pelvis pushes while walking at 0.4 m/s (green: walked on to 9 s, red: fell)")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "grid.png"), dpi=90)
    print("wrote %s" % os.path.join(a.out, "grid.png"))


if __name__ == "__main__":
    main()
