#!/usr/bin/python3
"""compare_push_sweep.py: checks a push-map sweep against the single-process sweep (push_sweep).

    compare_push_sweep.py DIR [--directions front,back,left,right] [--max 80] [--resolution 10]

Runs build/host/bin/push_sweep (bisection per direction, one process) with --max and --resolution
chosen so that every impulse it tries lies on the sweep's grid, then compares each of its trials
(recovered or not, pelvis deviation in mm, time back in s, sole motion in mm, as push_sweep prints
them) with the sweep job of the same direction and impulse in DIR/results.csv (`sweep.py aggregate
DIR` first), and its largest recovered / smallest failed impulse with DIR/push_map.csv.
Exit status 0 when everything agrees, 1 when something differs, 2 on bad input.
"""
import argparse
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PUSH_SWEEP = os.path.join(ROOT, 'build', 'host', 'bin', 'push_sweep')
DEGREES = {'front': 0, 'left': 90, 'back': 180, 'right': 270}
TRIAL = re.compile(r'^\s+(\w+)\s+([\d.]+) N s: (recovered|FAILED)\s+pelvis moved\s+([\d.]+) mm, back in\s+(-?[\d.]+) s, '
                   r'soles moved\s+([\d.]+) mm')
ROW = re.compile(r'^\s+(front|back|left|right)\s+(>= )?([\d.]+)\s+([\d.]+|-)\s*$')


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('dir')
    p.add_argument('--directions', default='front,back,left,right')
    p.add_argument('--max', default='80')
    p.add_argument('--resolution', default='10')
    a = p.parse_args()
    path = os.path.join(a.dir, 'results.csv')
    if not os.path.exists(path):
        print('compare_push_sweep: %s is missing (run sweep.py aggregate %s)' % (path, a.dir), file=sys.stderr)
        return 2
    with open(path) as f:
        rows = list(csv.DictReader(f))
    grid = {}
    for r in rows:
        grid[(float(r['direction_deg']), float(r['impulse_Ns']))] = r
    cmd = [PUSH_SWEEP, '--directions', a.directions, '--max', a.max, '--resolution', a.resolution]
    print('compare_push_sweep: ' + ' '.join(cmd), flush=True)
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        print(out.stdout + out.stderr, file=sys.stderr)
        return 2
    same = differ = 0
    for line in out.stdout.splitlines():
        m = TRIAL.match(line)
        if not m:
            continue
        name, impulse = m.group(1), float(m.group(2))
        key = (float(DEGREES[name]), impulse)
        if key not in grid:
            print('  %s %.1f N s: not in the sweep %s (choose --max/--resolution on its grid)' % (name, impulse, a.dir))
            differ += 1
            continue
        r = grid[key]
        theirs = (m.group(3) == 'recovered', m.group(4), m.group(5), m.group(6))
        mine = (r['push_recovered'] == '1', '%.1f' % (1e3 * float(r['push_max_pelvis_dev_m'])),
                '%.2f' % float(r['push_recover_time_s']), '%.1f' % (1e3 * float(r['push_max_sole_move_m'])))
        ok = theirs == mine
        same += ok
        differ += not ok
        print('  %-5s %5.1f N s: push_sweep %-9s %6s mm %5s s %5s mm | sweep job %-4s %-9s %6s mm %5s s %5s mm  %s' %
              (name, impulse, 'recovered' if theirs[0] else 'FAILED', *theirs[1:], r['id'],
               'recovered' if mine[0] else 'FAILED', *mine[1:], 'same' if ok else 'DIFFERENT'))
    with open(os.path.join(a.dir, 'push_map.csv')) as f:
        pmap = {float(r['direction_deg']): r for r in csv.DictReader(f)}
    for line in out.stdout.splitlines():
        m = ROW.match(line)
        if not m:
            continue
        r = pmap[float(DEGREES[m.group(1)])]
        theirs = (float(m.group(3)), None if m.group(4) == '-' else float(m.group(4)))
        mine = (float(r['largest_recovered']) if r['largest_recovered'] else 0.0,
                float(r['smallest_failed']) if r['smallest_failed'] else None)
        # push_sweep brackets the limit to --resolution; on a grid of that step both agree.
        ok = theirs == mine
        same += ok
        differ += not ok
        print('  %-5s largest recovered / smallest failed: push_sweep %s / %s, sweep %s / %s  %s' %
              (m.group(1), theirs[0], theirs[1], mine[0], mine[1], 'same' if ok else 'DIFFERENT'))
    print('compare_push_sweep: %d same, %d different' % (same, differ))
    return 0 if differ == 0 and same > 0 else 1


if __name__ == '__main__':
    sys.exit(main())
