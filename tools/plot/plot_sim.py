#!/usr/bin/python3
"""plot_sim.py: standard figures of a simulation log (build/host/bin/sim --log FILE.csv) as PNG.

usage: plot_sim.py LOG.csv [--out DIR] [--foot-length M] [--foot-width M]

Writes into DIR (default: next to the log, named after it):
  <name>_com_cop.png     CoM and centre of pressure x and y versus time, pelvis and CoM height
  <name>_footprints.png  top view: footprints (sole rectangles while the foot carries load),
                         CoM and CoP paths
  <name>_joints.png      every joint's position and applied torque versus time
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

REQUIRED = ['t', 'base_z', 'com_x', 'com_y', 'com_z', 'cop_x', 'cop_y', 'l_foot_fz', 'r_foot_fz',
            'l_sole_x', 'l_sole_y', 'l_sole_yaw', 'r_sole_x', 'r_sole_y', 'r_sole_yaw']


def load(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError('%s: no data rows' % path)
    header = rows[0]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ValueError('%s: missing columns %s (not a sim log?)' % (path, ', '.join(missing)))
    cols = {name: [] for name in header}
    for row in rows[1:]:
        for name, value in zip(header, row):
            cols[name].append(float(value) if value else math.nan)
    return header, cols


def footprint(x, y, yaw, length, width):
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(length / 2, width / 2), (-length / 2, width / 2), (-length / 2, -width / 2), (length / 2, -width / 2)]
    return [(x + c * a - s * b, y + s * a + c * b) for a, b in corners]


def plot_com_cop(cols, out):
    t = cols['t']
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, axis in enumerate('xy'):
        ax[i].plot(t, cols['com_' + axis], label='CoM ' + axis)
        ax[i].plot(t, cols['cop_' + axis], label='CoP ' + axis, alpha=0.7, linewidth=0.8)
        ax[i].set_ylabel(axis + ' (m)')
        ax[i].legend(loc='upper right')
        ax[i].grid(True, alpha=0.3)
    ax[2].plot(t, cols['base_z'], label='pelvis z')
    ax[2].plot(t, cols['com_z'], label='CoM z')
    ax[2].set_ylabel('height (m)')
    ax[2].set_xlabel('t (s)')
    ax[2].legend(loc='upper right')
    ax[2].grid(True, alpha=0.3)
    fig.suptitle('centre of mass and centre of pressure')
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_footprints(cols, out, length, width):
    fig, ax = plt.subplots(figsize=(8, 6))
    for side, color in (('l', 'tab:blue'), ('r', 'tab:red')):
        last = None
        for x, y, yaw, fz in zip(cols[side + '_sole_x'], cols[side + '_sole_y'], cols[side + '_sole_yaw'],
                                 cols[side + '_foot_fz']):
            if not fz > 20.0:
                continue  # foot in the air
            if last is not None and math.hypot(x - last[0], y - last[1]) < 0.01 and abs(yaw - last[2]) < 0.02:
                continue  # same footprint
            ax.add_patch(Polygon(footprint(x, y, yaw, length, width), closed=True, fill=False, edgecolor=color))
            last = (x, y, yaw)
        ax.plot([], [], color=color, label=('left' if side == 'l' else 'right') + ' footprints')
    ax.plot(cols['com_x'], cols['com_y'], 'k-', label='CoM')
    ax.plot(cols['cop_x'], cols['cop_y'], 'g.', markersize=1, alpha=0.5, label='CoP')
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('x (m)')
    ax.set_ylabel('y (m)')
    ax.grid(True, alpha=0.3)
    ax.legend(loc='upper right')
    ax.set_title('footprints in the plane')
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def plot_joints(header, cols, out):
    joints = [c[2:] for c in header if c.startswith('q_')]
    if not joints:
        return False
    fig, ax = plt.subplots(2, 1, figsize=(10, 8), sharex=True)
    for j in joints:
        ax[0].plot(cols['t'], cols['q_' + j], linewidth=0.8, label=j)
        if 'tau_' + j in cols:
            ax[1].plot(cols['t'], cols['tau_' + j], linewidth=0.8)
    ax[0].set_ylabel('q (rad)')
    ax[1].set_ylabel('applied torque (N m)')
    ax[1].set_xlabel('t (s)')
    ax[0].legend(fontsize=6, ncol=6, loc='upper right')
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return True


def main(argv):
    p = argparse.ArgumentParser(description='Standard figures of a sim log.')
    p.add_argument('log')
    p.add_argument('--out', default=None, help='output folder (default: the log\'s folder)')
    p.add_argument('--foot-length', type=float, default=0.26, help='sole length, m (atlas_v5 foot box)')
    p.add_argument('--foot-width', type=float, default=0.134, help='sole width, m')
    a = p.parse_args(argv)
    try:
        header, cols = load(a.log)
    except (OSError, ValueError) as e:
        print('plot_sim: %s' % e, file=sys.stderr)
        return 1
    out_dir = a.out or os.path.dirname(os.path.abspath(a.log))
    os.makedirs(out_dir, exist_ok=True)
    stem = os.path.join(out_dir, os.path.splitext(os.path.basename(a.log))[0])
    written = [stem + '_com_cop.png', stem + '_footprints.png']
    plot_com_cop(cols, written[0])
    plot_footprints(cols, written[1], a.foot_length, a.foot_width)
    if plot_joints(header, cols, stem + '_joints.png'):
        written.append(stem + '_joints.png')
    for w in written:
        print(w)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
