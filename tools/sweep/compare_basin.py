#!/usr/bin/python3
"""compare_basin.py: checks a basin sweep (examples/basin_x_both.sweep) against the experiment's map.

    compare_basin.py DIR EXPERIMENT_CSV     e.g. build/host/sweep/basin_x_both build/host/experiments/basin_x_both.csv

EXPERIMENT_CSV is `experiments --only basins --out D`'s phase_s,dv_mps,steps (one process, the
whole grid); DIR/results.csv the sweep's (one job per cell, `sweep.py aggregate DIR` first).
Cells are matched on (phase, dv) to 1e-9 (the experiment writes 6 significant digits); every
cell of the experiment must be in the sweep with the same steps. Exit status 0 when all agree.
"""
import csv
import sys


def key(phase, dv):
    return (round(float(phase), 9), round(float(dv), 9))


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1] + '/results.csv') as f:
        sweep = {key(r['phase_s'], r['dv_mps']): r['steps'] for r in csv.DictReader(f)}
    with open(sys.argv[2]) as f:
        exp = {key(r['phase_s'], r['dv_mps']): r['steps'] for r in csv.DictReader(f)}
    missing = [k for k in exp if k not in sweep]
    differ = [(k, exp[k], sweep[k]) for k in exp if k in sweep and sweep[k] != exp[k]]
    for k, e, s in differ[:20]:
        print('  phase %g s, dv %g m/s: experiment %s steps, sweep %s' % (k[0], k[1], e, s))
    print('compare_basin: %d cells, %d same, %d different, %d not in the sweep' %
          (len(exp), len(exp) - len(differ) - len(missing), len(differ), len(missing)))
    return 0 if not differ and not missing and exp else 1


if __name__ == '__main__':
    sys.exit(main())
