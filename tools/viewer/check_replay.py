#!/usr/bin/python3
"""check_replay.py: checks a replay file against the sim CSV log of the same run.

usage: check_replay.py REPLAY.json LOG.csv [--urdf FILE] [--pos-tol M] [--rot-tol RAD] [--point-tol M] [--force-tol N]

Every frame must have a log row at the same time, every link pose must match the pose the URDF's
kinematics (tools/viewer/urdf_fk.py, numpy: independent of the simulation's C++ and ODE) gives
for the row's base pose and joint positions, and CoM, CoP and the foot forces must match the
row's. Prints the largest differences; exits 1 naming the first mismatch.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_to_replay import DEFAULT_URDF, log_link_poses, read_log  # noqa: E402
from urdf_fk import Robot, quat_matrix  # noqa: E402


def rotation_angle(r1, r2):
    c = (np.trace(r1.T @ r2) - 1) / 2
    return math.acos(max(-1.0, min(1.0, c)))


def check(replay_path, log_path, urdf, pos_tol, rot_tol, force_tol, point_tol):
    with open(replay_path) as f:
        d = json.load(f)
    cols = read_log(log_path)
    robot = Robot(urdf)
    problems = []
    frames = d['frames']
    if len(frames) != len(cols['t']):
        problems.append('%d frames, the log has %d rows' % (len(frames), len(cols['t'])))
    names = [l['name'] for l in d['links']]
    for name, link in zip(names, d['links']):
        if name not in robot.links:
            problems.append('link %s is not in %s' % (name, urdf))
        elif len(link['shapes']) != len(robot.links[name]):
            problems.append('link %s: %d shapes, the URDF has %d' % (name, len(link['shapes']), len(robot.links[name])))
    worst = {'pos_m': 0.0, 'rot_rad': 0.0, 'com_m': 0.0, 'cop_m': 0.0, 'force_N': 0.0}
    for k, fr in enumerate(frames[:len(cols['t'])]):
        if abs(fr['t'] - cols['t'][k]) > 1e-4:
            problems.append('frame %d: t = %g, the log row t = %g' % (k, fr['t'], cols['t'][k]))
            break
        poses = log_link_poses(robot, cols, k)
        a = fr['links']
        for i, name in enumerate(names):
            p = poses[name]
            dp = float(np.linalg.norm(np.array(a[7 * i:7 * i + 3]) - p[:3, 3]))
            dr = rotation_angle(quat_matrix(*a[7 * i + 3:7 * i + 7]), p[:3, :3])
            worst['pos_m'], worst['rot_rad'] = max(worst['pos_m'], dp), max(worst['rot_rad'], dr)
            if dp > pos_tol or dr > rot_tol:
                problems.append('frame %d (t = %g): link %s is %.2f mm / %.2f mrad from the log\'s pose' %
                                (k, fr['t'], name, 1e3 * dp, 1e3 * dr))
        dc = float(np.linalg.norm(np.array(fr['com']) - [cols['com_x'][k], cols['com_y'][k], cols['com_z'][k]]))
        worst['com_m'] = max(worst['com_m'], dc)
        if dc > point_tol:
            problems.append('frame %d: CoM %.2f mm from the log\'s' % (k, 1e3 * dc))
        log_has_cop = math.isfinite(cols['cop_x'][k])
        if (fr['cop'] is not None) != log_has_cop:
            problems.append('frame %d: CoP %s in the replay, %s in the log' % (k, fr['cop'], 'one' if log_has_cop else 'none'))
        elif log_has_cop:
            dcop = math.hypot(fr['cop'][0] - cols['cop_x'][k], fr['cop'][1] - cols['cop_y'][k])
            worst['cop_m'] = max(worst['cop_m'], dcop)
            if dcop > point_tol:
                problems.append('frame %d: CoP %.2f mm from the log\'s' % (k, 1e3 * dcop))
        for foot, side in enumerate('lr'):
            f = np.array(fr['forces'][foot][3:])
            df = float(np.linalg.norm(f - [cols[side + '_foot_f' + a][k] for a in 'xyz']))
            worst['force_N'] = max(worst['force_N'], df)
            if df > force_tol:
                problems.append('frame %d: %s foot force %.1f N from the log\'s' % (k, side, df))
        if len(problems) > 20:
            break
    return problems, worst, len(frames)


def main():
    ap = argparse.ArgumentParser(description='check a replay file against the CSV log of the same run')
    ap.add_argument('replay')
    ap.add_argument('log')
    ap.add_argument('--urdf', default=DEFAULT_URDF)
    ap.add_argument('--pos-tol', type=float, default=5e-4, help='m (the replay rounds to 0.1 mm)')
    ap.add_argument('--rot-tol', type=float, default=1e-3, help='rad (quaternions rounded to 1e-4)')
    ap.add_argument('--point-tol', type=float, default=5e-4, help='m, CoM and CoP (rounded to 0.1 mm)')
    ap.add_argument('--force-tol', type=float, default=0.5, help='N (rounded to 0.1 N)')
    a = ap.parse_args()
    try:
        problems, worst, n = check(a.replay, a.log, a.urdf, a.pos_tol, a.rot_tol, a.force_tol, a.point_tol)
    except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
        sys.exit('check_replay: %s' % e)
    print('check_replay: %d frames; largest differences: link position %.3f mm, link rotation %.3f mrad, '
          'CoM %.3f mm, CoP %.3f mm, foot force %.2f N' % (n, 1e3 * worst['pos_m'], 1e3 * worst['rot_rad'],
                                                          1e3 * worst['com_m'], 1e3 * worst['cop_m'], worst['force_N']))
    for p in problems[:20]:
        print('  ' + p)
    sys.exit(1 if problems else 0)


if __name__ == '__main__':
    main()
