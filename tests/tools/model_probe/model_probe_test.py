#!/usr/bin/python3
"""model_probe_test.py: build/host/bin/model-probe seen from outside (JSON lines, numpy checks).

Checks the header against the data it describes (sizes, names, the base-velocity convention
visible in the base frame's Jacobian), internal consistency of each output line (M symmetric
positive definite, tau = M a + h, C v = momentum, Jcom = C[:3] / mass), a frame Jacobian column
against central differences of the probe's own frame positions, and that every kind of bad input
ends the run with a message naming the line and a non-zero exit. Prints "N passed, M failed".
"""
import json
import math
import os
import random
import subprocess
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..', '..'))
PROBE = os.path.join(ROOT, 'build', 'host', 'bin', 'model-probe')
passed = failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print('FAIL: ' + what)


def run(lines):
    p = subprocess.run([PROBE], input=''.join(l + '\n' for l in lines), capture_output=True, text=True)
    # Strict JSON: Python's parser takes NaN and Infinity, which JSON does not have.
    def no_constant(name):
        raise ValueError('not JSON: ' + name)
    try:
        out = [json.loads(l, parse_constant=no_constant) for l in p.stdout.splitlines()]
    except ValueError as e:
        return 99, [], 'invalid JSON on stdout: %s' % e
    return p.returncode, out, p.stderr


def random_state(header, rng):
    quat = [rng.gauss(0, 1) for _ in range(4)]
    n = math.sqrt(sum(x * x for x in quat))
    q = [rng.uniform(-1, 1) for _ in range(3)] + [x / n for x in quat] + \
        [rng.uniform(-0.4, 0.4) for _ in header['joints']]
    v = [rng.uniform(-1, 1) for _ in range(header['nv'])]
    a = [rng.uniform(-2, 2) for _ in range(header['nv'])]
    return q, v, a


rc, out, err = run([])
check(rc == 0 and len(out) == 1, 'header alone: exit %d, %d lines, %s' % (rc, len(out), err))
header = out[0]
nq, nv = header['nq'], header['nv']
check(nq == 7 + len(header['joints']) and nv == 6 + len(header['joints']), 'sizes match the joint list')
check(header['quat_order'] in ('wxyz', 'xyzw'), 'quat_order given')
check(set(header['base_velocity_frame']) == {'linear', 'angular'}, 'base_velocity_frame for both parts')
check(header['base_velocity_order'] in ('linear_first', 'angular_first'), 'base_velocity_order given')

rng = random.Random(4)
states = [random_state(header, rng) for _ in range(5)]
rc, out, err = run([json.dumps({'q': q, 'v': v, 'a': a}) for q, v, a in states])
check(rc == 0 and len(out) == 6, 'five states: exit %d, %d lines' % (rc, len(out)))
for (q, v, a), r in zip(states, out[1:]):
    M, h, tau = np.array(r['M']), np.array(r['h']), np.array(r['tau'])
    C = np.array(r['C'])
    check(M.shape == (nv, nv) and np.array_equal(M, M.T), 'M is nv x nv and symmetric')
    check(np.linalg.eigvalsh(M).min() > 0, 'M positive definite')
    check(np.abs(tau - (M @ np.array(a) + h)).max() <= 1e-10 * np.abs(tau).max(), 'tau = M a + h')
    check(np.abs(C @ np.array(v) - np.array(r['momentum'])).max() <= 1e-12 * np.abs(r['momentum']).max(),
          'C v = momentum')
    check(np.abs(np.array(r['Jcom']) - C[:3] / r['mass']).max() <= 1e-14, 'Jcom = C[:3] / mass')
    check(set(r['frames']) == set(header['frames']), 'every frame reported')
    base = r['frames'][header['frames'][0]]
    R = np.array(base['rot']).reshape(3, 3)
    J = np.array(base['J'])
    # With base-frame linear velocity first, the base frame's J[0:3, 0:3] is its rotation.
    lin = slice(0, 3) if header['base_velocity_order'] == 'linear_first' else slice(3, 6)
    expected = R if header['base_velocity_frame']['linear'] == 'base' else np.eye(3)
    check(np.abs(J[0:3, lin] - expected).max() < 1e-14, 'base linear-velocity convention as declared')

# A joint column of a frame Jacobian against central differences of that frame's position.
q, v, a = states[0]
frame = header['frames'][-1]
j = len(header['joints']) - 1
eps = 1e-6
qp, qm = list(q), list(q)
qp[7 + j] += eps
qm[7 + j] -= eps
rc, fd, err = run([json.dumps({'q': x, 'v': v, 'a': a}) for x in (q, qp, qm)])
col = np.array(fd[1]['frames'][frame]['J'])[0:3, 6 + j]
diff = (np.array(fd[2]['frames'][frame]['pos']) - np.array(fd[3]['frames'][frame]['pos'])) / (2 * eps)
check(np.abs(col - diff).max() < 1e-8, 'J column of %s matches finite differences' % frame)

good = json.dumps({'q': q, 'v': v, 'a': a})
bad_cases = {
    'wrong length': json.dumps({'q': q[:-1], 'v': v, 'a': a}),
    'not finite': json.dumps({'q': q, 'v': v[:-1] + [float('nan')], 'a': a}),
    'overflow': '{"q": %s, "v": %s, "a": [1e999%s]}' % (json.dumps(q), json.dumps(v),
                                                          ''.join(', %r' % x for x in a[1:])),
    'bad JSON': good[:-5],
    'missing key': json.dumps({'q': q, 'v': v}),
    'unknown key': json.dumps({'q': q, 'v': v, 'a': a, 'x': 1}),
    'not a number': json.dumps({'q': q, 'v': v, 'a': a[:-1] + ['1']}),
    'not an object': json.dumps([q, v, a]),
    'quaternion': json.dumps({'q': q[:3] + [2 * x for x in q[3:7]] + q[7:], 'v': v, 'a': a}),
    # Issue 17 item 15: finite but huge input printed nan/inf (not JSON) with exit 0.
    'huge velocity': json.dumps({'q': q, 'v': [1e308] + v[1:], 'a': a}),
    'huge position': json.dumps({'q': q[:2] + [1e308] + q[3:], 'v': v, 'a': a}),  # m g z overflows
}
for name, line in bad_cases.items():
    rc, out, err = run([good, line, good])
    check(rc != 0 and 'input line 2' in err and len(out) == 2 and
          (name not in ('overflow', 'huge velocity', 'huge position') or 'not finite' in err),
          '%s: exit %d, %d output lines, stderr %r' % (name, rc, len(out), err.strip()))

p = subprocess.run([PROBE, '--bogus'], capture_output=True, text=True)
check(p.returncode == 2 and 'not expected: --bogus' in p.stderr, '--bogus: exit %d %r' % (p.returncode, p.stderr))

print('%d passed, %d failed' % (passed, failed))
sys.exit(1 if failed else 0)
