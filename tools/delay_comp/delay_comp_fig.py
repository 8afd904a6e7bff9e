#!/usr/bin/python3
# delay_comp_fig.py: the fixed-delay compensation figure (thesis 6.2.4, issue 21): per pelvis
# push direction, the largest standing push recovered with no command delay, with a delay of T
# ticks uncompensated, and with it compensated (sim --delay-comp on), by bisection on the
# impulse of a 0.1 s push at t = 3 s judged by sim --summary-kv (push_recovered: no fall, no step,
# pelvis back within 2 cm within 3 s); standing without a push: CoM tracking error (estimate vs
# reference) and oscillation (joint-rate RMS, torque first-difference RMS) from the log over
# [3, 8] s; and walking 6 s at 0.4 m/s: CoM tracking RMS and largest foot placement error
# (sim --summary-kv) per delay in --walk-latency, uncompensated and compensated.
#
#   /usr/bin/python3 tools/delay_comp/delay_comp_fig.py --sim build/host/bin/sim --latency 2,8 \
#       --walk-latency 1,2,4,8 --out build/host/delay_comp [--max 120] [--resolution 5] [--jobs 2]
#
# Writes OUT/push.csv, OUT/standing.csv, OUT/walking.csv, OUT/delay_comp.png and prints Markdown
# tables.
import argparse
import concurrent.futures
import csv
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DIRECTIONS = {'front': (1.0, 0.0), 'back': (-1.0, 0.0), 'left': (0.0, 1.0), 'right': (0.0, -1.0)}
PUSH_T_S, PUSH_DUR_S = 3.0, 0.1


def kv_of(stdout):
    for line in stdout.splitlines():
        if line.startswith('sim-kv:'):
            return dict(f.split('=', 1) for f in line[len('sim-kv:'):].split())
    return None


def config_args(latency, comp):
    args = ['--latency-ticks', str(latency)]
    if comp:
        args += ['--delay-comp', 'on']
    return args


def trial(sim, latency, comp, direction, impulse):
    dx, dy = DIRECTIONS[direction]
    f = impulse / PUSH_DUR_S
    cmd = [sim, '--scenario', 'stand', '--duration', str(PUSH_T_S + 3.5), '--quiet', '--summary-kv',
           '--push', 't=%g,body=pelvis,fx=%r,fy=%r,fz=0,dur=%g' % (PUSH_T_S, f * dx, f * dy, PUSH_DUR_S)]
    cmd += config_args(latency, comp)
    p = subprocess.run(cmd, capture_output=True, text=True)
    kv = kv_of(p.stdout)
    if kv is None or 'push_recovered' not in kv:
        sys.exit('delay_comp_fig: no result from %s\n%s' % (' '.join(cmd), p.stderr))
    return kv['push_recovered'] == '1'


def largest_recovered(sim, latency, comp, direction, max_ns, resolution_ns):
    """Bisection on [0, max_ns]: (largest recovered, smallest failed or None)."""
    if trial(sim, latency, comp, direction, max_ns):
        return max_ns, None
    lo, hi = 0.0, max_ns
    for _ in range(64):
        if hi - lo <= resolution_ns:
            break
        mid = 0.5 * (lo + hi)
        if trial(sim, latency, comp, direction, mid):
            lo = mid
        else:
            hi = mid
    return lo, hi


def standing(sim, latency, comp, out_dir):
    log = os.path.join(out_dir, 'stand_lat%d_%s.csv' % (latency, 'on' if comp else 'off'))
    cmd = [sim, '--scenario', 'stand', '--duration', '8', '--quiet', '--log', log] + config_args(latency, comp)
    p = subprocess.run(cmd, capture_output=True, text=True)
    with open(log) as f:
        rows = list(csv.DictReader(f))
    rows = [r for r in rows if float(r['t']) >= 3.0]
    if not rows:
        sys.exit('delay_comp_fig: empty log %s\n%s' % (log, p.stderr))
    qd = [k for k in rows[0] if k.startswith('qd_')]
    tau = [k for k in rows[0] if k.startswith('tau_')]
    com_err = [math.hypot(float(r['com_est_x']) - float(r['com_ref_x']), float(r['com_est_y']) - float(r['com_ref_y']))
               for r in rows]
    qd_rms = math.sqrt(np.mean([float(r[k]) ** 2 for r in rows for k in qd]))
    t = np.array([[float(r[k]) for k in tau] for r in rows])
    dtau_rms = float(np.sqrt(np.mean(np.diff(t, axis=0) ** 2)))
    fell = 'result: standing' not in p.stdout
    return {'com_err_rms_mm': 1e3 * math.sqrt(np.mean(np.square(com_err))), 'joint_rate_rms_radps': qd_rms,
            'dtau_rms_Nm': dtau_rms, 'fell': fell}


def walking(sim, latency, comp):
    cmd = [sim, '--scenario', 'walk', '--duration', '6', '--quiet', '--summary-kv'] + config_args(latency, comp)
    p = subprocess.run(cmd, capture_output=True, text=True)
    kv = kv_of(p.stdout)
    if kv is None or 'walk_com_tracking_rms_m' not in kv:
        sys.exit('delay_comp_fig: no result from %s\n%s' % (' '.join(cmd), p.stderr))
    return {'com_tracking_rms_mm': 1e3 * float(kv['walk_com_tracking_rms_m']),
            'max_placement_error_mm': 1e3 * float(kv['walk_max_placement_error_m']), 'fell': kv['walk_fell'] == '1'}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--sim', default='build/host/bin/sim')
    ap.add_argument('--latency', default='2,8', help='comma-separated delays, ticks (standing)')
    ap.add_argument('--walk-latency', default='1,2,4,8', help='comma-separated delays, ticks (walking)')
    ap.add_argument('--out', default='build/host/delay_comp')
    ap.add_argument('--max', type=float, default=120.0, help='largest impulse tried, N s')
    ap.add_argument('--resolution', type=float, default=5.0, help='bisection bracket, N s')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--directions', default='front,back,left,right')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    latencies = [int(x) for x in a.latency.split(',')]
    dirs = a.directions.split(',')
    configs = [(0, False)] + [(t, c) for t in latencies for c in (False, True)]
    name = {cfg: ('no delay' if cfg[0] == 0 else 'T=%d %s' % (cfg[0], 'comp on' if cfg[1] else 'comp off'))
            for cfg in configs}
    push = {}
    stand = {}
    with concurrent.futures.ProcessPoolExecutor(max_workers=a.jobs) as pool:
        futures = {pool.submit(largest_recovered, a.sim, c[0], c[1], d, a.max, a.resolution): (c, d)
                   for c in configs for d in dirs}
        sfut = {pool.submit(standing, a.sim, c[0], c[1], a.out): c for c in configs}
        walk_configs = [(0, False)] + [(int(t), c) for t in a.walk_latency.split(',') for c in (False, True)]
        wfut = {pool.submit(walking, a.sim, c[0], c[1]): c for c in walk_configs}
        for k, fut in enumerate(concurrent.futures.as_completed(futures)):
            push[futures[fut]] = fut.result()
            c, d = futures[fut]
            print('  [%d/%d] %-14s %-5s recovered %.1f N s' % (k + 1, len(futures), name[c], d, push[(c, d)][0]),
                  flush=True)
        for fut in sfut:
            stand[sfut[fut]] = fut.result()
        walk = {wfut[fut]: fut.result() for fut in wfut}
    with open(os.path.join(a.out, 'walking.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['latency_ticks', 'delay_comp', 'com_tracking_rms_mm', 'max_placement_error_mm', 'fell'])
        for c in walk_configs:
            r = walk[c]
            w.writerow([c[0], 'on' if c[1] else 'off', r['com_tracking_rms_mm'], r['max_placement_error_mm'], int(r['fell'])])
    with open(os.path.join(a.out, 'push.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['latency_ticks', 'delay_comp', 'direction', 'largest_recovered_Ns', 'smallest_failed_Ns'])
        for c in configs:
            for d in dirs:
                lo, hi = push[(c, d)]
                w.writerow([c[0], 'on' if c[1] else 'off', d, lo, '' if hi is None else hi])
    with open(os.path.join(a.out, 'standing.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['latency_ticks', 'delay_comp', 'com_err_rms_mm', 'joint_rate_rms_radps', 'dtau_rms_Nm', 'fell'])
        for c in configs:
            s = stand[c]
            w.writerow([c[0], 'on' if c[1] else 'off', s['com_err_rms_mm'], s['joint_rate_rms_radps'], s['dtau_rms_Nm'],
                        int(s['fell'])])
    print('\n| configuration | ' + ' | '.join('%s (N s)' % d for d in dirs) +
          ' | CoM error RMS (mm) | joint rate RMS (rad/s) | torque step RMS (N m) |')
    print('|---|' + '---|' * (len(dirs) + 3))
    for c in configs:
        s = stand[c]
        print('| %s | ' % name[c] + ' | '.join('%.0f' % push[(c, d)][0] for d in dirs) +
              ' | %.2f | %.4f | %.2f%s |' % (s['com_err_rms_mm'], s['joint_rate_rms_radps'], s['dtau_rms_Nm'],
                                             ' (fell)' if s['fell'] else ''))
    print('\n| walking 6 s, 0.4 m/s | ' + ' | '.join('T=%d off / on' % t for t in sorted({c[0] for c in walk_configs if c[0]})) +
          ' | no delay |')
    print('|---|' + '---|' * (len({c[0] for c in walk_configs})))
    lat = sorted({c[0] for c in walk_configs if c[0]})
    for key, label in (('com_tracking_rms_mm', 'CoM tracking RMS (mm)'), ('max_placement_error_mm', 'largest foot placement error (mm)')):
        print('| %s | ' % label + ' | '.join('%.1f / %.1f' % (walk[(t, False)][key], walk[(t, True)][key]) for t in lat) +
              ' | %.1f |' % walk[(0, False)][key])
    fig, ax = plt.subplots(1, 3, figsize=(17, 4.5))
    width = 0.8 / len(configs)
    x = np.arange(len(dirs))
    for i, c in enumerate(configs):
        ax[0].bar(x + i * width, [push[(c, d)][0] for d in dirs], width, label=name[c])
    ax[0].set_xticks(x + 0.4 - width / 2)
    ax[0].set_xticklabels(dirs)
    ax[0].set_ylabel('largest recovered pelvis push, N s (0.1 s)')
    ax[0].set_title('standing push recovery, resolution %.0f N s' % a.resolution)
    ax[0].legend()
    labels = [name[c] for c in configs]
    ax[1].bar(np.arange(len(configs)) - 0.2, [stand[c]['joint_rate_rms_radps'] for c in configs], 0.4,
              label='joint rate RMS, rad/s')
    ax2 = ax[1].twinx()
    ax2.bar(np.arange(len(configs)) + 0.2, [stand[c]['dtau_rms_Nm'] for c in configs], 0.4, color='tab:red',
            label='torque step RMS, N m')
    ax[1].set_xticks(np.arange(len(configs)))
    ax[1].set_xticklabels(labels, rotation=15)
    ax[1].set_ylabel('joint rate RMS, rad/s')
    ax2.set_ylabel('torque first difference RMS (5 ms), N m')
    ax[1].set_title('standing without a push, 3-8 s')
    ax[1].legend(loc='upper left')
    ax2.legend(loc='upper right')
    ax[2].plot([0] + lat, [walk[(0, False)]['com_tracking_rms_mm']] + [walk[(t, False)]['com_tracking_rms_mm'] for t in lat],
               'o-', label='CoM tracking RMS, comp off')
    ax[2].plot([0] + lat, [walk[(0, False)]['com_tracking_rms_mm']] + [walk[(t, True)]['com_tracking_rms_mm'] for t in lat],
               's-', label='CoM tracking RMS, comp on')
    ax[2].plot([0] + lat, [walk[(0, False)]['max_placement_error_mm']] + [walk[(t, False)]['max_placement_error_mm'] for t in lat],
               'o--', label='largest placement error, comp off')
    ax[2].plot([0] + lat, [walk[(0, False)]['max_placement_error_mm']] + [walk[(t, True)]['max_placement_error_mm'] for t in lat],
               's--', label='largest placement error, comp on')
    ax[2].set_xlabel('command latency, ticks (1 ms)')
    ax[2].set_ylabel('mm')
    ax[2].set_title('walking 6 s at 0.4 m/s')
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    png = os.path.join(a.out, 'delay_comp.png')
    fig.savefig(png, dpi=110)
    print('\nfigure: %s' % png)


if __name__ == '__main__':
    main()
