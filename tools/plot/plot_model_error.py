#!/usr/bin/python3
"""plot_model_error.py: thesis Fig. 6.3 style figure of a modelling-error run (sim --model-error-comp on).

usage: plot_model_error.py LOG.csv [--reference REF.csv] [--start S] [--out FILE.png]

LOG.csv is a sim log written with --model-error-comp on (it has the me_* columns); REF.csv an
optional error-free run drawn dashed. Rows: CoM (x, y, z), pelvis roll, left knee minus right
knee (the right knee is the reference, as in the thesis), positions on the left and their
accelerations (central differences of the log, smoothed over 100 ms; axes
clipped to the 1st-99th percentile) on the right; the bottom
row the estimated generalised force tau_err (base force in world axes, z in red; the knees'
entries). A vertical line marks S, when the compensation starts ramping in. Writes FILE.png
(default: next to the log, <name>_fig6_3.png). Needs python3-matplotlib (/usr/bin/python3).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

REQUIRED = ['t', 'com_x', 'com_y', 'com_z', 'base_qw', 'base_qx', 'base_qy', 'base_qz', 'q_l_leg_kny',
            'q_r_leg_kny', 'me_fx', 'me_fy', 'me_fz', 'me_l_leg_kny', 'me_r_leg_kny']


def load(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    if len(rows) < 3:
        raise ValueError('%s: fewer than two data rows' % path)
    header = rows[0]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ValueError('%s: missing columns %s (a sim log written with --model-error-comp on?)' %
                         (path, ', '.join(missing)))
    cols = {name: [] for name in header}
    for line, row in enumerate(rows[1:], start=2):
        for name, value in zip(header, row):
            try:
                cols[name].append(float(value) if value else math.nan)
            except ValueError:
                raise ValueError('%s:%d: column %s is not a number: %r' % (path, line, name, value))
    w, x, y, z = cols['base_qw'], cols['base_qx'], cols['base_qy'], cols['base_qz']
    cols['roll'] = [math.atan2(2 * (a * b + c * d), 1 - 2 * (b * b + c * c)) for a, b, c, d in zip(w, x, y, z)]
    cols['knee_diff'] = [l - r for l, r in zip(cols['q_l_leg_kny'], cols['q_r_leg_kny'])]
    return cols


def acceleration(t, x, smooth_s=0.1):
    """Second central difference, then a moving average over smooth_s."""
    n = len(t)
    acc = [math.nan] * n
    for i in range(1, n - 1):
        h1, h2 = t[i] - t[i - 1], t[i + 1] - t[i]
        if h1 > 0 and h2 > 0:
            acc[i] = 2.0 * ((x[i + 1] - x[i]) / h2 - (x[i] - x[i - 1]) / h1) / (h1 + h2)
    dt = (t[-1] - t[0]) / max(1, n - 1)
    k = max(1, int(round(smooth_s / dt)))
    out = []
    for i in range(n):
        window = [a for a in acc[max(0, i - k // 2):i + k // 2 + 1] if not math.isnan(a)]
        out.append(sum(window) / len(window) if window else math.nan)
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('log')
    ap.add_argument('--reference')
    ap.add_argument('--start', type=float, default=None, help='compensation start, s (a vertical line)')
    ap.add_argument('--out')
    a = ap.parse_args(argv)
    try:
        run = load(a.log)
        ref = load(a.reference) if a.reference else None
    except (OSError, ValueError) as e:
        print('plot_model_error: %s' % e, file=sys.stderr)
        return 1
    out = a.out or os.path.splitext(a.log)[0] + '_fig6_3.png'

    fig = plt.figure(figsize=(11, 11))
    grid = fig.add_gridspec(4, 2)
    rows = [('CoM', [('com_x', 'x'), ('com_y', 'y'), ('com_z', 'z')], 'm'),
            ('pelvis roll', [('roll', 'roll')], 'rad'),
            ('knee (left - right)', [('knee_diff', 'l - r')], 'rad')]
    colours = ['tab:blue', 'tab:green', 'tab:red']
    for r, (title, keys, unit) in enumerate(rows):
        ax_p, ax_a = fig.add_subplot(grid[r, 0]), fig.add_subplot(grid[r, 1])
        for (key, label), colour in zip(keys, colours):
            base = run[key][0] if key.startswith('com') else 0.0  # CoM relative to its start
            ax_p.plot(run['t'], [v - base for v in run[key]], color=colour, label=label)
            ax_a.plot(run['t'], acceleration(run['t'], run[key]), color=colour, label=label)
            if ref:
                rbase = ref[key][0] if key.startswith('com') else 0.0
                ax_p.plot(ref['t'], [v - rbase for v in ref[key]], color=colour, ls='--', lw=0.8)
        finite = sorted(v for line in ax_a.get_lines() for v in line.get_ydata() if not math.isnan(v))
        if len(finite) > 100:
            lo, hi = finite[len(finite) // 100], finite[-len(finite) // 100 - 1]
            pad = 0.2 * (hi - lo) + 1e-9
            ax_a.set_ylim(lo - pad, hi + pad)
        ax_p.set_ylabel('%s (%s)%s' % (title, unit, ', rel. start' if title == 'CoM' else ''))
        ax_a.set_ylabel('%s acc. (%s/s^2)' % (title, unit))
        for ax in (ax_p, ax_a):
            ax.grid(True, alpha=0.3)
            if a.start is not None:
                ax.axvline(a.start, color='k', lw=0.8)
        ax_p.legend(loc='best', fontsize=7)
    ax = fig.add_subplot(grid[3, :])
    for key, label, colour in (('me_fx', 'F x', 'tab:blue'), ('me_fy', 'F y', 'tab:green'),
                               ('me_fz', 'F z', 'tab:red'), ('me_l_leg_kny', 'left knee (N m)', 'tab:purple'),
                               ('me_r_leg_kny', 'right knee (N m)', 'tab:orange')):
        ax.plot(run['t'], run[key], color=colour, label=label)
    if a.start is not None:
        ax.axvline(a.start, color='k', lw=0.8)
    ax.set_ylabel('tau_err (N, N m)')
    ax.set_xlabel('t (s)')
    ax.grid(True, alpha=0.3)
    ax.legend(loc='best', fontsize=7, ncol=5)
    fig.suptitle('Generalised modelling-error force (thesis Eq. 6.4, Fig. 6.3 style): %s%s' %
                 (os.path.basename(a.log), ' (dashed: %s)' % os.path.basename(a.reference) if ref else ''),
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(out)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
