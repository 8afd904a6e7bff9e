#!/usr/bin/python3
"""reach_grid.py: `make reach-grid`: the reach workspace grid of issue 16 for both hands.

usage: reach_grid.py SIM OUT_DIR [--jobs N] [--duration S] [--quick]

Runs `sim --scenario reach` (50 QuickStep iterations, the setting of the reach tests) for a grid
of palm targets in front of and beside the robot, for each hand, and writes OUT_DIR/grid.csv
(hand, target, ground-truth palm error, IK shortfall, reachable, smallest self-collision
distance, fall prevention, result) and OUT_DIR/reach_grid.png (top views per height, colour =
ground-truth palm error, crosses = outside the IK's workspace). Prints progress and a summary;
exit status 1 when a reachable target ends farther than 1 cm from the palm, a run falls, or a
self-collision pair touches.
"""
import argparse
import concurrent.futures
import csv
import os
import re
import subprocess
import sys

XS = [0.30, 0.45, 0.60]
YS_RIGHT = [-0.50, -0.35, -0.20, -0.05, 0.10]  # mirrored for the left hand
ZS = [0.80, 1.00, 1.20, 1.40]


def run(sim, hand, target, duration):
    args = [sim, '--scenario', 'reach', '--hand', hand, '--target', '%.3f,%.3f,%.3f' % target,
            '--duration', str(duration), '--quiet', '--ode-iterations', '50']
    out = subprocess.run(args, capture_output=True, text=True)
    text = out.stdout + out.stderr
    def grab(pattern, cast=float):
        m = re.search(pattern, text)
        return cast(m.group(1)) if m else None
    return {
        'hand': hand, 'x': target[0], 'y': target[1], 'z': target[2],
        'error_mm': grab(r'final hand error ([0-9.]+) mm'),
        'ik_shortfall_mm': grab(r'IK stops ([0-9.]+) mm short') or grab(r'IK is within ([0-9.]+) mm'),
        'reachable': 'OUTSIDE the reachable workspace' not in text,
        'min_pair_mm': grab(r'smallest checked pair distance ([0-9.-]+) mm \(plant\)'),
        'fall_prevention': 'TRIGGERED' in text,
        'standing': 'result: standing' in text,
        'exit': out.returncode,
    }


def plot(rows, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, len(ZS), figsize=(4 * len(ZS), 7), sharex=True, sharey=True)
    for r, hand in enumerate(['left', 'right']):
        for c, z in enumerate(ZS):
            ax = axes[r][c]
            pts = [p for p in rows if p['hand'] == hand and abs(p['z'] - z) < 1e-9]
            ok = [p for p in pts if p['reachable']]
            out = [p for p in pts if not p['reachable']]
            sc = ax.scatter([p['y'] for p in ok], [p['x'] for p in ok], c=[p['error_mm'] for p in ok], cmap='viridis',
                            vmin=0, vmax=10, s=120, edgecolors='k')
            ax.scatter([p['y'] for p in out], [p['x'] for p in out], marker='x', c='r', s=80)
            for p in ok:
                ax.annotate('%.0f' % p['error_mm'], (p['y'], p['x']), textcoords='offset points', xytext=(0, 9),
                            ha='center', fontsize=7)
            ax.set_title('%s hand, z = %.2f m' % (hand, z), fontsize=9)
            ax.invert_xaxis()
            if c == 0:
                ax.set_ylabel('x (forward), m')
            if r == 1:
                ax.set_xlabel('y (left), m')
    fig.colorbar(sc, ax=axes, label='ground-truth palm error after 10 s, mm (x: outside the IK workspace)')
    fig.suptitle('reach workspace grid (sim --scenario reach, 50 QuickStep iterations)')
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('sim')
    ap.add_argument('out')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--duration', type=float, default=10.0)
    ap.add_argument('--quick', action='store_true', help='one height per hand (smoke test)')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    zs = ZS[1:2] if a.quick else ZS
    cases = []
    for hand in ['left', 'right']:
        for x in XS:
            for y in YS_RIGHT:
                for z in zs:
                    cases.append((hand, (x, -y if hand == 'left' else y, z)))
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run, a.sim, h, t, a.duration) for h, t in cases]
        for i, f in enumerate(concurrent.futures.as_completed(futures)):
            rows.append(f.result())
            r = rows[-1]
            print('reach-grid %3d/%d  %-5s (%.2f, %.2f, %.2f)  error %s mm  %s%s' % (
                i + 1, len(cases), r['hand'], r['x'], r['y'], r['z'], r['error_mm'],
                'reachable' if r['reachable'] else 'outside the workspace',
                '' if r['standing'] else '  FELL'), flush=True)
    rows.sort(key=lambda r: (r['hand'], r['z'], r['x'], r['y']))
    with open(os.path.join(a.out, 'grid.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    reach = [r for r in rows if r['reachable']]
    bad = [r for r in reach if r['error_mm'] is None or r['error_mm'] > 10.0]
    fell = [r for r in rows if not r['standing'] or r['exit'] != 0]
    touch = [r for r in rows if r['min_pair_mm'] is None or r['min_pair_mm'] <= 0.0]
    worst = max((r['error_mm'] for r in reach if r['error_mm'] is not None), default=float('nan'))
    print('reach-grid: %d targets, %d reachable (worst palm error %.1f mm), %d outside the workspace; '
          '%d reachable beyond 1 cm, %d falls, %d self-collision contacts' % (
              len(rows), len(reach), worst, len(rows) - len(reach), len(bad), len(fell), len(touch)))
    try:
        plot(rows, os.path.join(a.out, 'reach_grid.png'))
        print('reach-grid: %s' % os.path.join(a.out, 'reach_grid.png'))
    except ImportError:
        print('reach-grid: matplotlib missing: no figure (make setup)')
    return 1 if bad or fell or touch else 0


if __name__ == '__main__':
    sys.exit(main())
