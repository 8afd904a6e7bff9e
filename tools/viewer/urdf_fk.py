# urdf_fk.py: a URDF's links, collision shapes and forward kinematics in numpy, for the replay
# converter and checker (independent of the simulation's C++ kinematics and of ODE).
import math
import xml.etree.ElementTree as ET

import numpy as np


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def axis_angle_matrix(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def transform(rot, pos):
    t = np.eye(4)
    t[:3, :3] = rot
    t[:3, 3] = pos
    return t


def quat_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def matrix_quat(m):
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix."""
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2 * math.sqrt(1 + tr)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    else:
        i = int(np.argmax([m[0, 0], m[1, 1], m[2, 2]]))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2 * math.sqrt(1 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0] * 4
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (m[j, i] + m[i, j]) / s
        q[1 + k] = (m[k, i] + m[i, k]) / s
    q = np.array(q)
    return -q if q[0] < 0 else q


def _origin(el):
    o = el.find('origin') if el is not None else None
    xyz = [float(v) for v in o.get('xyz', '0 0 0').split()] if o is not None else [0, 0, 0]
    rpy = [float(v) for v in o.get('rpy', '0 0 0').split()] if o is not None else [0, 0, 0]
    return transform(rpy_matrix(*rpy), xyz)


class Robot:
    """Links (name, collision shapes), joints, the root, and link poses for (base pose, q)."""

    def __init__(self, path):
        root = ET.parse(path).getroot()
        self.links = {}
        for link in root.findall('link'):
            shapes = []
            for c in link.findall('collision'):
                g = c.find('geometry')
                t = _origin(c)
                shape = {'pos': t[:3, 3].tolist(), 'quat': matrix_quat(t[:3, :3]).tolist()}
                if g.find('box') is not None:
                    shape.update(type='box', size=[float(v) for v in g.find('box').get('size').split()])
                elif g.find('sphere') is not None:
                    shape.update(type='sphere', radius=float(g.find('sphere').get('radius')), length=0.0)
                elif g.find('cylinder') is not None:
                    cy = g.find('cylinder')
                    capsule = (c.get('name') or '').endswith('capsule')
                    shape.update(type='capsule' if capsule else 'cylinder', radius=float(cy.get('radius')),
                                 length=float(cy.get('length')))
                else:
                    raise ValueError('%s: link %s has a collision that is not a box, sphere or cylinder' % (path, link.get('name')))
                shapes.append(shape)
            self.links[link.get('name')] = shapes
        self.joints = []  # (name, type, parent, child, origin 4x4, axis)
        children = set()
        for j in root.findall('joint'):
            axis = j.find('axis')
            self.joints.append((j.get('name'), j.get('type'), j.find('parent').get('link'), j.find('child').get('link'),
                                _origin(j), [float(v) for v in axis.get('xyz').split()] if axis is not None else [1, 0, 0]))
            children.add(j.find('child').get('link'))
        roots = [n for n in self.links if n not in children]
        if len(roots) != 1:
            raise ValueError('%s: expected one root link, found %s' % (path, roots))
        self.root = roots[0]

    def link_poses(self, base, q):
        """World 4x4 poses of every link; base: 4x4 root pose, q: joint name -> position."""
        poses = {self.root: base}
        pending = list(self.joints)
        while pending:
            rest = []
            for name, jtype, parent, child, origin, axis in pending:
                if parent not in poses:
                    rest.append((name, jtype, parent, child, origin, axis))
                    continue
                motion = np.eye(4)
                if jtype in ('revolute', 'continuous'):
                    motion[:3, :3] = axis_angle_matrix(axis, q[name])
                elif jtype == 'prismatic':
                    motion[:3, 3] = np.asarray(axis) / np.linalg.norm(axis) * q[name]
                poses[child] = poses[parent] @ origin @ motion
            if len(rest) == len(pending):
                raise ValueError('the joint tree is not connected')
            pending = rest
        return poses
