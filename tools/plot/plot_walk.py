#!/usr/bin/python3
"""plot_walk.py: walking figures of a `sim --scenario walk --log FILE.csv` log as PNG, in the style
of the thesis's Fig. 4.2 (CoM and swing feet, desired dashed vs actual, CoM acceleration) and
Fig. 4.6 (footprints, CoM and CoP in the ground plane, planned vs actual).

usage: plot_walk.py LOG.csv [--out DIR] [--t0 S] [--t1 S]

Writes into DIR (default: next to the log, named after it):
  <name>_walk_tracking.png   CoM x, y, z; left/right foot x and z; CoM x/y acceleration (finite
                             differences of the CoM velocity, clipped at +-3 m/s^2 as Fig. 4.2)
  <name>_walk_ground.png     top view: footstep targets (dashed) and the soles where they landed,
                             actual and planned CoM and CoP paths
Plant positions are shown in the controller's world frame (origin at the soles' midpoint at t = 0).
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

REQUIRED = ['t', 'com_x', 'com_y', 'com_z', 'cop_x', 'cop_y', 'l_sole_x', 'l_sole_y', 'l_sole_z', 'l_sole_yaw',
            'r_sole_x', 'r_sole_y', 'r_sole_z', 'r_sole_yaw', 'l_foot_fz', 'r_foot_fz', 'walk_phase', 'walk_steps',
            'com_plan_x', 'com_plan_y', 'com_plan_z', 'cop_plan_x', 'cop_plan_y', 'step_x', 'step_y', 'step_yaw',
            'l_foot_ref_x', 'l_foot_ref_z', 'r_foot_ref_x', 'r_foot_ref_z']
FOOT_HALF = (0.13, 0.067)  # sole half length and width, m (the model's contact points)


def load(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    if len(rows) < 3:
        raise ValueError('%s: no data rows' % path)
    header = rows[0]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ValueError('%s: missing columns %s (not a walking log? run sim --scenario walk --log)' %
                         (path, ', '.join(missing)))
    cols = {name: [] for name in header}
    for row in rows[1:]:
        for name, value in zip(header, row):
            cols[name].append(float(value) if value else math.nan)
    return cols


def rect(x, y, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1)):
        px, py = sx * FOOT_HALF[0], sy * FOOT_HALF[1]
        pts.append((x + c * px - s * py, y + s * px + c * py))
    return pts


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('log')
    ap.add_argument('--out')
    ap.add_argument('--t0', type=float, default=-1e9)
    ap.add_argument('--t1', type=float, default=1e9)
    a = ap.parse_args(argv)
    try:
        d = load(a.log)
    except (OSError, ValueError) as e:
        print('plot_walk: %s' % e, file=sys.stderr)
        return 2
    out = a.out or os.path.dirname(os.path.abspath(a.log))
    os.makedirs(out, exist_ok=True)
    name = os.path.splitext(os.path.basename(a.log))[0]
    ox = 0.5 * (d['l_sole_x'][0] + d['r_sole_x'][0])
    oy = 0.5 * (d['l_sole_y'][0] + d['r_sole_y'][0])
    idx = [i for i, t in enumerate(d['t']) if a.t0 <= t <= a.t1]
    if len(idx) < 3:
        print('plot_walk: no rows in [%g, %g] s' % (a.t0, a.t1), file=sys.stderr)
        return 2
    t = [d['t'][i] for i in idx]
    g = lambda c, off=0.0: [d[c][i] - off for i in idx]
    walking = [d['walk_mode'][i] == 2 for i in idx] if 'walk_mode' in d else [True] * len(idx)

    # Fig. 4.2 style.
    fig, ax = plt.subplots(5, 1, figsize=(10, 12), sharex=True)
    ax[0].plot(t, g('com_x', ox), 'b', label='com x')
    ax[0].plot(t, g('com_plan_x'), 'b--', label='com x_d (plan)')
    ax[0].plot(t, g('l_sole_x', ox), 'g', label='fl x')
    ax[0].plot(t, g('l_foot_ref_x'), 'g--', label='fl x_d')
    ax[0].plot(t, g('r_sole_x', ox), 'r', label='fr x')
    ax[0].plot(t, g('r_foot_ref_x'), 'r--', label='fr x_d')
    ax[0].set_ylabel('x [m]')
    ax[1].plot(t, g('com_y', oy), 'b', label='com y')
    ax[1].plot(t, g('com_plan_y'), 'b--', label='com y_d')
    ax[1].plot(t, g('cop_plan_y'), 'k:', label='cop y (plan)')
    ax[1].set_ylabel('y [m]')
    # Targets exist once the whole-body controller runs (wbc_mode 2 handover, 3 balance).
    wbc = [d['wbc_mode'][i] >= 2 for i in idx] if 'wbc_mode' in d else [True] * len(idx)
    mask = lambda v: [x if w else math.nan for x, w in zip(v, wbc)]
    ax[2].plot(t, g('com_z'), 'b', label='com z')
    ax[2].plot(t, mask(g('com_plan_z')), 'b--', label='com z_d (estimator frame)')
    ax[2].set_ylabel('com z [m]')
    ax[3].plot(t, g('l_sole_z'), 'g', label='fl z')
    ax[3].plot(t, mask(g('l_foot_ref_z')), 'g--', label='fl z_d (estimator frame)')
    ax[3].plot(t, g('r_sole_z'), 'r', label='fr z')
    ax[3].plot(t, mask(g('r_foot_ref_z')), 'r--', label='fr z_d (estimator frame)')
    ax[3].set_ylabel('foot z [m]')
    # CoM acceleration from finite differences of the CoM position twice (clipped at +-3 m/s^2).
    cx, cy = g('com_x'), g('com_y')
    acc_x, acc_y, ta = [], [], []
    for k in range(1, len(t) - 1):
        h0, h1 = t[k] - t[k - 1], t[k + 1] - t[k]
        if h0 <= 0 or h1 <= 0:
            continue
        clip = lambda v: max(-3.0, min(3.0, v))
        acc_x.append(clip(((cx[k + 1] - cx[k]) / h1 - (cx[k] - cx[k - 1]) / h0) / (0.5 * (h0 + h1))))
        acc_y.append(clip(((cy[k + 1] - cy[k]) / h1 - (cy[k] - cy[k - 1]) / h0) / (0.5 * (h0 + h1))))
        ta.append(t[k])
    ax[4].plot(ta, acc_x, 'b', lw=0.6, label='com xdd')
    ax[4].plot(ta, acc_y, 'm', lw=0.6, label='com ydd')
    ax[4].set_ylabel('acc [m/s^2]')
    ax[4].set_xlabel('t [s]')
    for k in range(5):
        ax[k].grid(True, alpha=0.3)
        ax[k].legend(loc='upper right', fontsize=7, ncol=3)
    # Shade single support (walk_phase 2 = swing, 3 = late swing).
    ph = g('walk_phase')
    for k in range(5):
        start = None
        for i, p in enumerate(ph + [0]):
            ss = p in (2, 3)
            if ss and start is None:
                start = t[i]
            if not ss and start is not None:
                ax[k].axvspan(start, t[i - 1], color='0.9', zorder=0)
                start = None
    fig.suptitle('%s: CoM and swing feet, desired (dashed) vs actual; single support shaded' % name)
    fig.tight_layout()
    p1 = os.path.join(out, name + '_walk_tracking.png')
    fig.savefig(p1, dpi=80)
    plt.close(fig)

    # Fig. 4.6 style: footprints and CoP in the ground plane.
    fig, ax = plt.subplots(figsize=(12, 5))
    steps = g('walk_steps')
    for k in range(1, len(idx)):
        if steps[k] != steps[k - 1]:
            i = idx[k]
            tx, ty, tyaw = d['step_x'][i], d['step_y'][i], d['step_yaw'][i]
            ax.add_patch(Polygon(rect(tx, ty, tyaw), closed=True, fill=False, ls='--', ec='k', lw=0.8))
            # The sole that just landed: the one closer to the target.
            dl = math.hypot(d['l_sole_x'][i] - ox - tx, d['l_sole_y'][i] - oy - ty)
            dr = math.hypot(d['r_sole_x'][i] - ox - tx, d['r_sole_y'][i] - oy - ty)
            s = 'l' if dl < dr else 'r'
            ax.add_patch(Polygon(rect(d[s + '_sole_x'][i] - ox, d[s + '_sole_y'][i] - oy, d[s + '_sole_yaw'][i]),
                                 closed=True, fill=True, alpha=0.25, fc='g' if s == 'l' else 'r', ec='none'))
    for s, c in (('l', 'g'), ('r', 'r')):
        i = idx[0]
        ax.add_patch(Polygon(rect(d[s + '_sole_x'][i] - ox, d[s + '_sole_y'][i] - oy, d[s + '_sole_yaw'][i]),
                             closed=True, fill=True, alpha=0.25, fc=c, ec='none'))
    cop_x = [x - ox for x, w in zip(g('cop_x'), walking) if w and not math.isnan(x)]
    cop_y = [y - oy for y, w in zip(g('cop_y'), walking) if w and not math.isnan(y)]
    ax.plot(cop_x, cop_y, '.', ms=1.0, color='orange', label='CoP (plant)')
    ax.plot([x for x, w in zip(g('cop_plan_x'), walking) if w], [y for y, w in zip(g('cop_plan_y'), walking) if w],
            'k:', lw=0.8, label='CoP planned')
    ax.plot(g('com_x', ox), g('com_y', oy), 'b', lw=1.0, label='CoM (plant)')
    ax.plot([x for x, w in zip(g('com_plan_x'), walking) if w], [y for y, w in zip(g('com_plan_y'), walking) if w],
            'b--', lw=0.8, label='CoM planned')
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.grid(True, alpha=0.3)
    ax.legend(loc='upper right', fontsize=8)
    ax.set_title('%s: footstep targets (dashed), soles at touchdown (filled), CoM and CoP' % name)
    fig.tight_layout()
    p2 = os.path.join(out, name + '_walk_ground.png')
    fig.savefig(p2, dpi=80)
    plt.close(fig)
    print('plot_walk: %s, %s' % (p1, p2))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
