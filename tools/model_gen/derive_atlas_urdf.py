#!/usr/bin/python3
"""derive_atlas_urdf.py: writes firmware/robot/atlas_v5.urdf from the OSRF drcsim Atlas v5 files.

usage: derive_atlas_urdf.py DRCSIM_DIR OUT_URDF
  DRCSIM_DIR holds atlas_v5_simple_shapes.urdf and multisense_sl_v4.urdf (osrf/drcsim,
  Apache-2.0; see firmware/robot/NOTICE.md). The project's URDF is the committed output; this
  script documents, and can repeat, how it was derived:
  - masses, inertias, joint origins, axes and limits are copied verbatim (the attribute text of
    the source files), the visual meshes are dropped;
  - the head (multisense_sl_v4.urdf) is merged onto joint neck_ry, its continuous lidar
    spindle `hokuyo_joint` becomes a fixed joint (the spindle's mass rides on the head);
  - the collision geometry is replaced by primitives only (boxes, spheres and capsules,
    because Debian's ODE lacks cylinder-cylinder and capsule-cylinder collision), sized by
    hand from the drcsim cylinders and boxes (numbers below, metres, link frames);
  - named frames are added as massless links on fixed joints: a sole per foot with its four
    contact corners, a palm per hand.
"""
import math
import sys
import xml.etree.ElementTree as ET

# Joint order of the generated model (the generator keeps the file order of joints): the
# order of drcsim's AtlasState for v5 (back, neck, left leg, right leg, left arm, right arm).
JOINT_ORDER = [
    'back_bkz', 'back_bky', 'back_bkx', 'neck_ry',
    'l_leg_hpz', 'l_leg_hpx', 'l_leg_hpy', 'l_leg_kny', 'l_leg_aky', 'l_leg_akx',
    'r_leg_hpz', 'r_leg_hpx', 'r_leg_hpy', 'r_leg_kny', 'r_leg_aky', 'r_leg_akx',
    'l_arm_shz', 'l_arm_shx', 'l_arm_ely', 'l_arm_elx', 'l_arm_wry', 'l_arm_wrx', 'l_arm_wry2',
    'r_arm_shz', 'r_arm_shx', 'r_arm_ely', 'r_arm_elx', 'r_arm_wry', 'r_arm_wrx', 'r_arm_wry2',
]

# Capsules: link -> [(name suffix, p0, p1, radius)], segment end points in the link frame (m).
# The arm links of both sides share local geometry (drcsim's left arm uses the right arm's
# frames rotated by pi about z), so one table serves both sides.
LEG_CAPSULES = {
    'uleg': [('capsule', (-0.010, 0.0, -0.060), (-0.045, 0.0, -0.300), 0.080)],
    'lleg': [('capsule', (0.035, 0.0, -0.030), (0.005, 0.0, -0.330), 0.065)],
}
ARM_CAPSULES = {
    'clav': [('capsule', (0.005, -0.015, 0.030), (0.005, -0.015, -0.190), 0.065)],
    'scap': [('capsule', (-0.005, -0.050, -0.014), (-0.005, -0.170, -0.014), 0.060)],
    'uarm': [('capsule', (0.0, 0.020, 0.0), (0.0, -0.090, 0.0), 0.065)],
    'larm': [('capsule', (0.0, -0.040, -0.010), (0.0, -0.180, -0.010), 0.055)],
    'ufarm': [('capsule', (0.0, 0.180, 0.0), (0.0, 0.040, 0.0), 0.055)],
    'hand': [('capsule', (0.0, -0.030, 0.0), (0.0, -0.130, 0.0), 0.050)],
}
TORSO_CAPSULES = {
    'pelvis': [('capsule', (0.005, 0.060, 0.030), (0.005, -0.060, 0.030), 0.130)],
    'utorso': [('capsule', (-0.080, 0.0, 0.150), (-0.080, 0.0, 0.450), 0.180),
               ('shoulder_capsule', (-0.030, 0.120, 0.580), (-0.030, -0.120, 0.580), 0.120)],
}
# Foot: one box per foot spanning drcsim's heel and toe boxes, x in [-0.09, 0.17],
# y in [-0.067, 0.067], bottom at z = -0.0741 (the bottom of both drcsim foot boxes).
FOOT_BOX_CENTER = (0.04, 0.0, -0.0491)
FOOT_BOX_SIZE = (0.26, 0.134, 0.05)
SOLE_ORIGIN = (0.04, 0.0, -0.0741)
SOLE_CORNERS = [('front_left', (0.13, 0.067, 0.0)), ('front_right', (0.13, -0.067, 0.0)),
                ('back_left', (-0.13, 0.067, 0.0)), ('back_right', (-0.13, -0.067, 0.0))]
PALM_ORIGIN = (0.0, -0.10, 0.0)   # on the hand link, near its centre of mass (y = -0.0816)
HEAD_BOXES = [('head_box', (-0.0503, 0.0, -0.00195), (0.1311, 0.12, 0.0591)),
              ('head_top_box', (-0.093, 0.0, 0.0868), (0.0468, 0.12, 0.1184))]
HOKUYO_BOX = ('hokuyo_box', (0.01885, 0.0, -0.02119), (0.08, 0.06, 0.04238))


def fmt(x):
    s = '%.9f' % x
    s = s.rstrip('0').rstrip('.')
    return '0' if s in ('-0', '') else s


def vec(v):
    return ' '.join(fmt(x) for x in v)


def capsule_origin(p0, p1):
    """Origin (xyz, rpy) and length of a URDF cylinder whose local z runs from p0 to p1."""
    d = [b - a for a, b in zip(p0, p1)]
    length = math.sqrt(sum(x * x for x in d))
    ux, uy, uz = (x / length for x in d)
    # R = Rz(yaw) Ry(pitch) maps z to u: u = (cos(yaw) sin(pitch), sin(yaw) sin(pitch), cos(pitch)).
    pitch = math.acos(max(-1.0, min(1.0, uz)))
    yaw = math.atan2(uy, ux) if abs(math.sin(pitch)) > 1e-12 else 0.0
    centre = [(a + b) / 2 for a, b in zip(p0, p1)]
    return centre, (0.0, pitch, yaw), length


def inertial_xml(inertial, indent):
    if inertial is None:
        return []
    o = inertial.find('origin')
    m = inertial.find('mass').attrib['value']
    ia = inertial.find('inertia').attrib
    xyz = o.attrib.get('xyz', '0 0 0') if o is not None else '0 0 0'
    rpy = o.attrib.get('rpy', '0 0 0') if o is not None else '0 0 0'
    keys = ['ixx', 'ixy', 'ixz', 'iyy', 'iyz', 'izz']
    inertia = ' '.join('%s="%s"' % (k, ia.get(k, '0')) for k in keys)
    p = ' ' * indent
    return [p + '<inertial>',
            p + '  <origin xyz="%s" rpy="%s"/>' % (xyz, rpy),
            p + '  <mass value="%s"/>' % m,
            p + '  <inertia %s/>' % inertia,
            p + '</inertial>']


def box_xml(name, centre, size):
    return ['    <collision name="%s">' % name,
            '      <origin xyz="%s" rpy="0 0 0"/>' % vec(centre),
            '      <geometry><box size="%s"/></geometry>' % vec(size),
            '    </collision>']


def capsule_xml(name, p0, p1, radius):
    centre, rpy, length = capsule_origin(p0, p1)
    return ['    <!-- capsule %s: segment (%s) -> (%s), radius %s -->' % (name, vec(p0), vec(p1), fmt(radius)),
            '    <collision name="%s">' % name,
            '      <origin xyz="%s" rpy="%s"/>' % (vec(centre), vec(rpy)),
            '      <geometry><cylinder radius="%s" length="%s"/></geometry>' % (fmt(radius), fmt(length)),
            '    </collision>']


def link_xml(name, inertial, collisions):
    out = ['  <link name="%s">' % name]
    out += inertial_xml(inertial, 4)
    out += collisions
    out.append('  </link>')
    return out


def joint_xml(j, type_override=None, comment=None):
    out = []
    if comment:
        out.append('  <!-- %s -->' % comment)
    jtype = type_override or j.attrib['type']
    out.append('  <joint name="%s" type="%s">' % (j.attrib['name'], jtype))
    o = j.find('origin')
    xyz = o.attrib.get('xyz', '0 0 0') if o is not None else '0 0 0'
    rpy = o.attrib.get('rpy', '0 0 0') if o is not None else '0 0 0'
    out.append('    <origin xyz="%s" rpy="%s"/>' % (xyz, rpy))
    out.append('    <parent link="%s"/>' % j.find('parent').attrib['link'])
    out.append('    <child link="%s"/>' % j.find('child').attrib['link'])
    if jtype != 'fixed':
        out.append('    <axis xyz="%s"/>' % j.find('axis').attrib['xyz'])
        lim = j.find('limit').attrib
        out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' %
                   (lim['lower'], lim['upper'], lim['effort'], lim['velocity']))
        d = j.find('dynamics')
        if d is not None:
            out.append('    <dynamics damping="%s" friction="%s"/>' %
                       (d.attrib.get('damping', '0'), d.attrib.get('friction', '0')))
    out.append('  </joint>')
    return out


def fixed_joint_xml(name, parent, child, xyz, rpy=(0.0, 0.0, 0.0)):
    return ['  <joint name="%s" type="fixed">' % name,
            '    <origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy)),
            '    <parent link="%s"/>' % parent,
            '    <child link="%s"/>' % child,
            '  </joint>']


HEADER = '''<?xml version="1.0"?>
<!--
  atlas_v5.urdf: the project's robot, an Atlas-class humanoid (30 actuated joints, 174.31 kg).

  Derived from the Atlas v5 description published by OSRF in drcsim (github.com/osrf/drcsim,
  commit 020259c1a12f5cb12fe0dc5151fdbd5a2edbeb68): atlas_description/urdf/atlas_v5_simple_shapes.urdf
  and multisense_sl_description/urdf/multisense_sl_v4.urdf, Copyright Open Source Robotics
  Foundation, licensed under the Apache License 2.0 (firmware/robot/LICENSE-Apache-2.0.txt);
  the mass data originate from Boston Dynamics (drc_skeleton_v5.cfg, "mass properties are not
  final"). Modified for this project by tools/model_gen/derive_atlas_urdf.py (see
  firmware/robot/NOTICE.md): visual meshes removed, collision geometry replaced by primitives,
  head merged with its lidar spindle fixed, sole/contact/palm frames added. Masses, inertias,
  joint origins, axes and limits are the drcsim values, unchanged.

  Conventions of this file (read by tools/model_gen and by the ODE simulation):
  - Root link `pelvis`, a floating base (no world link, no floating joint here).
  - Joints appear in the model's joint order (drcsim AtlasState order).
  - Left-arm frames: drcsim builds the left arm from the right arm's link frames rotated by pi
    about z (origin rpy of l_arm_shz and of l_arm_wry, l_arm_wry2), so four left-arm axes read
    -x/-y (l_arm_shx, l_arm_ely, l_arm_elx, l_arm_wry) where atlas_v5_raw.urdf has +x/+y. In
    the world at q = 0 those four point along +x/+y as in the raw file (the rotated frames
    compensate); l_arm_wry2 points along world -y (raw: +y), and the left-arm link frames,
    inertias and capsules are the right arm's, rotated. Kept exactly as drcsim has them: joint
    signs follow drcsim/Gazebo.
  - Collision geometry is boxes, spheres and capsules only. URDF has no capsule element: a
    <collision> whose name ends in "capsule" and whose geometry is a <cylinder> IS a capsule
    (a cylinder of that radius and length along the local z axis, capped by two hemispheres;
    ODE's dCreateCapsule(radius, length) has the same meaning). Each is preceded by a comment
    with its segment end points.
  - Named frames are massless links on fixed joints. A link named *_sole is a foot sole (origin
    at the bottom face centre of the foot box, z up along the foot, x forward); the links fixed
    to a sole are its contact points (the four bottom corners of the foot box). *_palm links
    are hand frames.
  - Limits: lower/upper rad, effort N*m, velocity rad/s; dynamics damping N*m*s/rad.

  Loading it in MuJoCo (the test oracle does this): MuJoCo's URDF importer ignores unknown
  elements and reads the <mujoco> element below; fusestatic="false" keeps the frame links as
  bodies, discardvisual drops visuals, inertiafromgeom="false" keeps massless frames massless.
  MuJoCo 2.2 welds a root link to the world, so for a floating base add
  <link name="world"/> and a joint of type "floating" from "world" to `pelvis` (the link must be
  called "world": MuJoCo accepts a free joint only on a top-level body). It becomes MuJoCo's
  free joint: qpos = [x y z qw qx qy qz], qvel = [world-frame linear velocity of the pelvis
  origin, pelvis-frame angular velocity]. MuJoCo keeps the capsule cylinders as cylinders
  (irrelevant for M, h and Jacobians). No inertia needs balanceinertia (all satisfy the
  triangle inequality).
-->
<robot name="atlas_v5">
  <mujoco>
    <compiler discardvisual="true" fusestatic="false" inertiafromgeom="false" balanceinertia="false"/>
  </mujoco>
'''


def main():
    src_dir, out_path = sys.argv[1], sys.argv[2]
    body = ET.parse(src_dir + '/atlas_v5_simple_shapes.urdf').getroot()
    head = ET.parse(src_dir + '/multisense_sl_v4.urdf').getroot()
    links = {l.attrib['name']: l for l in body.findall('link')}
    links.update({l.attrib['name']: l for l in head.findall('link')})
    joints = {j.attrib['name']: j for j in body.findall('joint')}
    head_joints = [j for j in head.findall('joint')]

    def collisions_for(name):
        out = []
        side, _, part = name.partition('_')
        table = {}
        if side in ('l', 'r') and part in LEG_CAPSULES:
            table = LEG_CAPSULES[part]
        elif side in ('l', 'r') and part in ARM_CAPSULES:
            table = ARM_CAPSULES[part]
        elif name in TORSO_CAPSULES:
            table = TORSO_CAPSULES[name]
        for suffix, p0, p1, r in table:
            out += capsule_xml('%s_%s' % (name, suffix), p0, p1, r)
        if side in ('l', 'r') and part == 'foot':
            out += box_xml('%s_foot_box' % side, FOOT_BOX_CENTER, FOOT_BOX_SIZE)
        if name == 'head':
            for n, c, s in HEAD_BOXES:
                out += box_xml(n, c, s)
        if name == 'hokuyo_link':
            out += box_xml(*HOKUYO_BOX)
        return out

    lines = HEADER.rstrip('\n').split('\n')
    order = ['pelvis', 'ltorso', 'mtorso', 'utorso', 'head']
    for side in ('l', 'r'):
        order += ['%s_%s' % (side, p) for p in ('uglut', 'lglut', 'uleg', 'lleg', 'talus', 'foot')]
    for side in ('l', 'r'):
        order += ['%s_%s' % (side, p) for p in ('clav', 'scap', 'uarm', 'larm', 'ufarm', 'lfarm', 'hand')]
    rest = [n for n in links if n not in order]
    lines.append('')
    lines.append('  <!-- links: drcsim inertials (m in kg, origin in m, inertia in kg*m^2 about the CoM) -->')
    for name in order + rest:
        lines += link_xml(name, links[name].find('inertial'), collisions_for(name))
    lines.append('')
    lines.append('  <!-- frame links (massless) -->')
    frames = []
    for side in ('l', 'r'):
        lines += link_xml('%s_sole' % side, None, [])
        frames += fixed_joint_xml('%s_sole_joint' % side, '%s_foot' % side, '%s_sole' % side, SOLE_ORIGIN)
        for corner, p in SOLE_CORNERS:
            n = '%s_sole_%s' % (side, corner)
            lines += link_xml(n, None, [])
            frames += fixed_joint_xml(n + '_joint', '%s_sole' % side, n, p)
    for side in ('l', 'r'):
        lines += link_xml('%s_palm' % side, None, [])
        frames += fixed_joint_xml('%s_palm_joint' % side, '%s_hand' % side, '%s_palm' % side, PALM_ORIGIN)

    lines.append('')
    lines.append('  <!-- actuated joints, in model order -->')
    for n in JOINT_ORDER:
        lines += joint_xml(joints[n])
    lines.append('')
    lines.append('  <!-- fixed joints: drcsim cameras, the merged multisense head, the added frames -->')
    for n, j in joints.items():
        if j.attrib['type'] == 'fixed':
            lines += joint_xml(j)
    for j in head_joints:
        if j.attrib['name'] == 'hokuyo_joint':
            lines += joint_xml(j, 'fixed', 'multisense lidar spindle: continuous in drcsim, fixed here (at angle 0)')
        else:
            lines += joint_xml(j)
    lines += frames
    lines.append('</robot>')
    missing = [n for n, j in joints.items() if j.attrib['type'] != 'fixed' and n not in JOINT_ORDER]
    if missing:
        sys.exit('derive_atlas_urdf: joints missing from JOINT_ORDER: %s' % missing)
    with open(out_path, 'w') as f:
        f.write('\n'.join(lines) + '\n')


if __name__ == '__main__':
    main()
