#!/usr/bin/python3
"""csv_to_replay.py: a replay file for the viewer from an existing sim CSV log (sim --log).

usage: csv_to_replay.py LOG.csv --out REPLAY.json [--urdf FILE] [--terrain flat|space]

The log holds the base pose and every joint position, so the link poses follow from the URDF's
kinematics; it also holds the CoM, the CoP, the foot forces and sole poses, the controller mode
and, for walks, the footstep target. It does not say which terrain the run had (the ground plane
is assumed; --terrain space draws none) nor where loose blocks went, nor the CoP of each foot
(forces are drawn at the sole origins), nor when the safety monitor tripped: for those, run the
simulation with --replay-out.
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from urdf_fk import Robot, matrix_quat, quat_matrix, transform  # noqa: E402

DEFAULT_URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'firmware', 'robot', 'atlas_v5.urdf')
# The names of the enums the log writes as numbers (firmware/controller/controller.cc,
# firmware/walking/walking_behaviour.cc, firmware/walking/gait_state_machine.cc).
CONTROLLER_MODES = ['unconfigured', 'startup', 'handover', 'balance', 'fallback', 'stopped']
WALK_MODES = ['standing', 'starting', 'walking', 'paused']
GAIT_PHASES = ['stand', 'double_support', 'swing', 'late_swing', 'paused']
REQUIRED = ['t', 'base_x', 'base_y', 'base_z', 'base_qw', 'base_qx', 'base_qy', 'base_qz', 'com_x', 'com_y', 'com_z',
            'cop_x', 'cop_y', 'l_foot_fx', 'l_foot_fy', 'l_foot_fz', 'r_foot_fx', 'r_foot_fy', 'r_foot_fz',
            'l_sole_x', 'l_sole_y', 'l_sole_z', 'r_sole_x', 'r_sole_y', 'r_sole_z', 'wbc_mode']


def read_log(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError('%s: no data rows' % path)
    header = rows[0]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ValueError('%s: missing columns %s (not a sim log?)' % (path, ', '.join(missing)))
    cols = {name: np.array([float(r[i]) if r[i] else math.nan for r in rows[1:]]) for i, name in enumerate(header)}
    return cols


def log_link_poses(robot, cols, k):
    """World poses of every link at log row k (base pose and q_<joint> columns)."""
    base = transform(quat_matrix(cols['base_qw'][k], cols['base_qx'][k], cols['base_qy'][k], cols['base_qz'][k]),
                     [cols['base_x'][k], cols['base_y'][k], cols['base_z'][k]])
    q = {}
    for name, jtype, *_ in robot.joints:
        if jtype == 'fixed':
            continue
        if 'q_' + name not in cols:
            raise ValueError('the log has no column q_%s (another robot?)' % name)
        q[name] = cols['q_' + name][k]
    return robot.link_poses(base, q)


def r(v, d=4):
    if not math.isfinite(v):
        return None
    x = round(float(v), d)
    return 0 if x == 0 else x


def convert(log_path, urdf_path, terrain):
    robot = Robot(urdf_path)
    cols = read_log(log_path)
    drawn = [robot.root] + [j[3] for j in robot.joints if robot.links[j[3]]]  # parent-first is not needed
    drawn = [n for i, n in enumerate(drawn) if robot.links[n] and n not in drawn[:i]]
    if drawn[0] != robot.root:
        raise ValueError('the root link %s has no collision shape: the viewer follows the first link' % robot.root)
    n = len(cols['t'])
    walk = 'step_x' in cols
    offset = (0.5 * (cols['l_sole_x'][0] + cols['r_sole_x'][0]), 0.5 * (cols['l_sole_y'][0] + cols['r_sole_y'][0]))
    phases, frames = [], []
    for k in range(n):
        poses = log_link_poses(robot, cols, k)
        links = []
        for name in drawn:
            p = poses[name]
            links += [r(v) for v in p[:3, 3]] + [r(v) for v in matrix_quat(p[:3, :3])]
        mode = int(cols['wbc_mode'][k])
        phase = CONTROLLER_MODES[mode] if 0 <= mode < len(CONTROLLER_MODES) else 'mode %d' % mode
        if walk:
            phase += ' / %s / %s' % (WALK_MODES[int(cols['walk_mode'][k])], GAIT_PHASES[int(cols['walk_phase'][k])])
        if phase not in phases:
            phases.append(phase)
        cop = None
        if math.isfinite(cols['cop_x'][k]):
            cop = [r(cols['cop_x'][k]), r(cols['cop_y'][k]), 0]
        forces = [[r(cols[s + '_sole_x'][k]), r(cols[s + '_sole_y'][k]), r(cols[s + '_sole_z'][k]),
                   r(cols[s + '_foot_fx'][k], 1), r(cols[s + '_foot_fy'][k], 1), r(cols[s + '_foot_fz'][k], 1)]
                  for s in ('l', 'r')]
        com = [r(cols['com_' + a][k]) for a in 'xyz']
        frame = {'t': r(cols['t'][k]), 'phase': phases.index(phase), 'links': links, 'com': com,
                 'com_ground': [com[0], com[1], 0], 'cop': cop, 'forces': forces}
        if walk and int(cols['walk_mode'][k]) != 0:
            frame['step'] = [r(cols['step_x'][k] + offset[0]), r(cols['step_y'][k] + offset[1]), 0, r(cols['step_yaw'][k])]
        frames.append(frame)
    dt = float(np.median(np.diff(cols['t']))) if n > 1 else 0.0
    return {'format': 'fw-replay', 'version': 1, 'source': 'csv ' + os.path.basename(log_path),
            'scenario': 'walk' if walk else 'unknown', 'terrain_name': terrain, 'duration_s': r(cols['t'][-1]),
            'frame_dt_s': dt, 'links': [{'name': name, 'shapes': robot.links[name]} for name in drawn],
            'terrain': [{'type': 'plane'}] if terrain == 'flat' else [], 'frames': frames, 'phases': phases}


def main():
    ap = argparse.ArgumentParser(description='a viewer replay file from a sim CSV log')
    ap.add_argument('log')
    ap.add_argument('--out', required=True)
    ap.add_argument('--urdf', default=DEFAULT_URDF, help='the robot of the log (default: the firmware robot)')
    ap.add_argument('--terrain', choices=['flat', 'space'], default='flat',
                    help='the log does not name its terrain: flat draws the ground plane, space none')
    a = ap.parse_args()
    try:
        d = convert(a.log, a.urdf, a.terrain)
    except (OSError, ValueError, KeyError, IndexError) as e:
        sys.exit('csv_to_replay: %s' % e)
    with open(a.out, 'w') as f:
        json.dump(d, f, separators=(',', ':'))
        f.write('\n')
    print('csv_to_replay: %s (%d frames, %d links)' % (a.out, len(d['frames']), len(d['links'])))


if __name__ == '__main__':
    main()
