#!/usr/bin/python3
"""plot_flywheel_push.py: one one-foot push with --middle off and --middle flywheel (two sim logs):
torso pitch (pelvis pitch + back_bky), CoM and CoP x relative to the stance sole, versus time.

usage: plot_flywheel_push.py OFF.csv FLYWHEEL.csv --push-t S --out FILE.png
Needs Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', 'plot'))
import matplotlib  # noqa: E402
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
from plot_sim import load  # noqa: E402


def pitch(c, i):
    w, x, y, z = c['base_qw'][i], c['base_qx'][i], c['base_qy'][i], c['base_qz'][i]
    return math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('off')
    ap.add_argument('flywheel')
    ap.add_argument('--push-t', type=float, required=True)
    ap.add_argument('--out', required=True)
    a = ap.parse_args()
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for path, label, style in ((a.off, 'off', 'C3'), (a.flywheel, 'flywheel', 'C0')):
        _, c = load(path)
        if 'q_back_bky' not in c:
            sys.exit('%s: no q_back_bky column' % path)
        t = c['t']
        keep = [i for i in range(len(t)) if a.push_t - 0.5 <= t[i] <= a.push_t + 2.5]
        tt = [t[i] for i in keep]
        axes[0].plot(tt, [pitch(c, i) + c['q_back_bky'][i] for i in keep], style, label=label + ' torso')
        axes[0].plot(tt, [pitch(c, i) for i in keep], style, ls='--', label=label + ' pelvis')
        axes[1].plot(tt, [c['com_x'][i] - c['l_sole_x'][i] for i in keep], style, label=label)
        axes[2].plot(tt, [c['cop_x'][i] - c['l_sole_x'][i] for i in keep], style, label=label)
    axes[0].set_ylabel('pitch (rad, + forward)')
    axes[1].set_ylabel('CoM x - sole x (m)')
    axes[2].set_ylabel('CoP x - sole x (m)')
    axes[2].set_xlabel('t (s)')
    for ax in axes:
        ax.axvspan(a.push_t, a.push_t + 0.1, color='k', alpha=0.15)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[1].set_ylim(-0.3, 0.3)
    axes[0].set_title('one foot, forward pelvis push 800 N x 0.1 s (shaded)')
    fig.tight_layout()
    fig.savefig(a.out, dpi=80)
    print('wrote', a.out)


if __name__ == '__main__':
    main()
