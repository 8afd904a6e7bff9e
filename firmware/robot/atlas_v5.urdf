<?xml version="1.0"?>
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

  <!-- links: drcsim inertials (m in kg, origin in m, inertia in kg*m^2 about the CoM) -->
  <link name="pelvis">
    <inertial>
      <origin xyz="0.0111 0 0.0271" rpy="0 0 0"/>
      <mass value="9.509"/>
      <inertia ixx="0.1244" ixy="0.0008" ixz="-0.0007" iyy="0.0958" iyz="-0.0005" izz="0.1167"/>
    </inertial>
    <!-- capsule pelvis_capsule: segment (0.005 0.06 0.03) -> (0.005 -0.06 0.03), radius 0.13 -->
    <collision name="pelvis_capsule">
      <origin xyz="0.005 0 0.03" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.13" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="ltorso">
    <inertial>
      <origin xyz="-0.0112984 -3.15366e-06 0.0746835" rpy="0 0 0"/>
      <mass value="2.270"/>
      <inertia ixx="0.0039092" ixy="-5.04491e-08" ixz="-0.000342157" iyy="0.00341694" iyz="4.87119e-07" izz="0.00174492"/>
    </inertial>
  </link>
  <link name="mtorso">
    <inertial>
      <origin xyz="-0.00816266 -0.0131245 0.0305974" rpy="0 0 0"/>
      <mass value="0.799"/>
      <inertia ixx="0.000454181" ixy="-6.10764e-05" ixz="3.94009e-05" iyy="0.000483282" iyz="5.27463e-05" izz="0.000444215"/>
    </inertial>
  </link>
  <link name="utorso">
    <inertial>
      <origin xyz="-0.0622 0.0023 0.3157" rpy="0 0 0"/>
      <mass value="84.409"/>
      <inertia ixx="1.577" ixy="-0.032" ixz="0.102" iyy="1.602" iyz="0.047" izz="0.565"/>
    </inertial>
    <!-- capsule utorso_capsule: segment (-0.08 0 0.15) -> (-0.08 0 0.45), radius 0.18 -->
    <collision name="utorso_capsule">
      <origin xyz="-0.08 0 0.3" rpy="0 0 0"/>
      <geometry><cylinder radius="0.18" length="0.3"/></geometry>
    </collision>
    <!-- capsule utorso_shoulder_capsule: segment (-0.03 0.12 0.58) -> (-0.03 -0.12 0.58), radius 0.12 -->
    <collision name="utorso_shoulder_capsule">
      <origin xyz="-0.03 0 0.58" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.12" length="0.24"/></geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="-0.075493 3.3383E-05 0.02774" rpy="0 0 0"/>
      <mass value="1.41984"/>
      <inertia ixx="0.0039688" ixy="-1.5797E-06" ixz="-0.00089293" iyy="0.0041178" iyz="-6.8415E-07" izz="0.0035243"/>
    </inertial>
    <collision name="head_box">
      <origin xyz="-0.0503 0 -0.00195" rpy="0 0 0"/>
      <geometry><box size="0.1311 0.12 0.0591"/></geometry>
    </collision>
    <collision name="head_top_box">
      <origin xyz="-0.093 0 0.0868" rpy="0 0 0"/>
      <geometry><box size="0.0468 0.12 0.1184"/></geometry>
    </collision>
  </link>
  <link name="l_uglut">
    <inertial>
      <origin xyz="0.00529262 -0.00344732 0.00313046" rpy="0 0 0"/>
      <mass value="1.959"/>
      <inertia ixx="0.00074276" ixy="-3.79607e-08" ixz="-2.79549e-05" iyy="0.000688179" iyz="-3.2735e-08" izz="0.00041242"/>
    </inertial>
  </link>
  <link name="l_lglut">
    <inertial>
      <origin xyz="0.0133341 0.0170484 -0.0312052" rpy="0 0 0"/>
      <mass value="0.898"/>
      <inertia ixx="0.000691326" ixy="-2.24344e-05" ixz="2.50508e-06" iyy="0.00126856" iyz="0.000137862" izz="0.00106487"/>
    </inertial>
  </link>
  <link name="l_uleg">
    <inertial>
      <origin xyz="0 0 -0.21" rpy="0 0 0"/>
      <mass value="8.204"/>
      <inertia ixx="0.09" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.02"/>
    </inertial>
    <!-- capsule l_uleg_capsule: segment (-0.01 0 -0.06) -> (-0.045 0 -0.3), radius 0.08 -->
    <collision name="l_uleg_capsule">
      <origin xyz="-0.0275 0 -0.18" rpy="0 2.996780155 3.141592654"/>
      <geometry><cylinder radius="0.08" length="0.242538657"/></geometry>
    </collision>
  </link>
  <link name="l_lleg">
    <inertial>
      <origin xyz="0.001 0 -0.187" rpy="0 0 0"/>
      <mass value="4.515"/>
      <inertia ixx="0.077" ixy="0" ixz="-0.003" iyy="0.076" iyz="0" izz="0.01"/>
    </inertial>
    <!-- capsule l_lleg_capsule: segment (0.035 0 -0.03) -> (0.005 0 -0.33), radius 0.065 -->
    <collision name="l_lleg_capsule">
      <origin xyz="0.02 0 -0.18" rpy="0 3.041924001 3.141592654"/>
      <geometry><cylinder radius="0.065" length="0.301496269"/></geometry>
    </collision>
  </link>
  <link name="l_talus">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.125"/>
      <inertia ixx="1.01674e-05" ixy="0" ixz="0" iyy="8.42775e-06" iyz="0" izz="1.30101e-05"/>
    </inertial>
  </link>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.027 0 -0.067" rpy="0 0 0"/>
      <mass value="2.410"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/>
    </inertial>
    <collision name="l_foot_box">
      <origin xyz="0.04 0 -0.0491" rpy="0 0 0"/>
      <geometry><box size="0.26 0.134 0.05"/></geometry>
    </collision>
  </link>
  <link name="r_uglut">
    <inertial>
      <origin xyz="0.00529262 0.00344732 0.00313046" rpy="0 0 0"/>
      <mass value="1.959"/>
      <inertia ixx="0.00074276" ixy="3.79607e-08" ixz="-2.79549e-05" iyy="0.000688179" iyz="3.2735e-08" izz="0.00041242"/>
    </inertial>
  </link>
  <link name="r_lglut">
    <inertial>
      <origin xyz="0.0133341 -0.0170484 -0.0312052" rpy="0 0 0"/>
      <mass value="0.898"/>
      <inertia ixx="0.000691326" ixy="2.24344e-05" ixz="2.50508e-06" iyy="0.00126856" iyz="-0.000137862" izz="0.00106487"/>
    </inertial>
  </link>
  <link name="r_uleg">
    <inertial>
      <origin xyz="0 0 -0.21" rpy="0 0 0"/>
      <mass value="8.204"/>
      <inertia ixx="0.09" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.02"/>
    </inertial>
    <!-- capsule r_uleg_capsule: segment (-0.01 0 -0.06) -> (-0.045 0 -0.3), radius 0.08 -->
    <collision name="r_uleg_capsule">
      <origin xyz="-0.0275 0 -0.18" rpy="0 2.996780155 3.141592654"/>
      <geometry><cylinder radius="0.08" length="0.242538657"/></geometry>
    </collision>
  </link>
  <link name="r_lleg">
    <inertial>
      <origin xyz="0.001 0 -0.187" rpy="0 0 0"/>
      <mass value="4.515"/>
      <inertia ixx="0.077" ixy="-0" ixz="-0.003" iyy="0.076" iyz="-0" izz="0.01"/>
    </inertial>
    <!-- capsule r_lleg_capsule: segment (0.035 0 -0.03) -> (0.005 0 -0.33), radius 0.065 -->
    <collision name="r_lleg_capsule">
      <origin xyz="0.02 0 -0.18" rpy="0 3.041924001 3.141592654"/>
      <geometry><cylinder radius="0.065" length="0.301496269"/></geometry>
    </collision>
  </link>
  <link name="r_talus">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.125"/>
      <inertia ixx="1.01674e-05" ixy="0" ixz="0" iyy="8.42775e-06" iyz="0" izz="1.30101e-05"/>
    </inertial>
  </link>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.027 0 -0.067" rpy="0 0 0"/>
      <mass value="2.41"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/>
    </inertial>
    <collision name="r_foot_box">
      <origin xyz="0.04 0 -0.0491" rpy="0 0 0"/>
      <geometry><box size="0.26 0.134 0.05"/></geometry>
    </collision>
  </link>
  <link name="l_clav">
    <inertial>
      <origin xyz="0 0 -0.084" rpy="0 0 0"/>
      <mass value="4.466"/>
      <inertia ixx="0.011" ixy="0" ixz="0" iyy="0.009" iyz="0.004" izz="0.004"/>
    </inertial>
    <!-- capsule l_clav_capsule: segment (0.005 -0.015 0.03) -> (0.005 -0.015 -0.19), radius 0.065 -->
    <collision name="l_clav_capsule">
      <origin xyz="0.005 -0.015 -0.08" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.065" length="0.22"/></geometry>
    </collision>
  </link>
  <link name="l_scap">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.899"/>
      <inertia ixx="0.00319" ixy="0" ixz="0" iyy="0.00583" iyz="0" izz="0.00583"/>
    </inertial>
    <!-- capsule l_scap_capsule: segment (-0.005 -0.05 -0.014) -> (-0.005 -0.17 -0.014), radius 0.06 -->
    <collision name="l_scap_capsule">
      <origin xyz="-0.005 -0.11 -0.014" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="l_uarm">
    <inertial>
      <origin xyz="0 0.065 0" rpy="0 0 0"/>
      <mass value="4.386"/>
      <inertia ixx="0.00656" ixy="0" ixz="0" iyy="0.00358" iyz="0" izz="0.00656"/>
    </inertial>
    <!-- capsule l_uarm_capsule: segment (0 0.02 0) -> (0 -0.09 0), radius 0.065 -->
    <collision name="l_uarm_capsule">
      <origin xyz="0 -0.035 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.065" length="0.11"/></geometry>
    </collision>
  </link>
  <link name="l_larm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.248"/>
      <inertia ixx="0.00265" ixy="0" ixz="0" iyy="0.00446" iyz="0" izz="0.00446"/>
    </inertial>
    <!-- capsule l_larm_capsule: segment (0 -0.04 -0.01) -> (0 -0.18 -0.01), radius 0.055 -->
    <collision name="l_larm_capsule">
      <origin xyz="0 -0.11 -0.01" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.055" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="l_ufarm">
    <inertial>
      <origin xyz="0.00015 0.08296 0.00037" rpy="0 0 0"/>
      <mass value="2.4798"/>
      <inertia ixx="0.012731" ixy="0" ixz="0" iyy="0.002857" iyz="0" izz="0.011948"/>
    </inertial>
    <!-- capsule l_ufarm_capsule: segment (0 0.18 0) -> (0 0.04 0), radius 0.055 -->
    <collision name="l_ufarm_capsule">
      <origin xyz="0 0.11 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.055" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="l_lfarm">
    <inertial>
      <origin xyz="0.00017 -0.02515 0.00163" rpy="0 0 0"/>
      <mass value="0.648"/>
      <inertia ixx="0.000764" ixy="0" ixz="0" iyy="0.000429" iyz="0" izz="0.000825"/>
    </inertial>
  </link>
  <link name="l_hand">
    <inertial>
      <origin xyz="0.00016 -0.08159 0.00002" rpy="0 0 0"/>
      <mass value="0.5839"/>
      <inertia ixx="0.000388" ixy="0" ixz="0" iyy="0.000477" iyz="0" izz="0.000379"/>
    </inertial>
    <!-- capsule l_hand_capsule: segment (0 -0.03 0) -> (0 -0.13 0), radius 0.05 -->
    <collision name="l_hand_capsule">
      <origin xyz="0 -0.08 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="r_clav">
    <inertial>
      <origin xyz="0 0 -0.084" rpy="0 0 0"/>
      <mass value="4.466"/>
      <inertia ixx="0.011" ixy="0" ixz="0" iyy="0.009" iyz="0.004" izz="0.004"/>
    </inertial>
    <!-- capsule r_clav_capsule: segment (0.005 -0.015 0.03) -> (0.005 -0.015 -0.19), radius 0.065 -->
    <collision name="r_clav_capsule">
      <origin xyz="0.005 -0.015 -0.08" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.065" length="0.22"/></geometry>
    </collision>
  </link>
  <link name="r_scap">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.899"/>
      <inertia ixx="0.00319" ixy="0" ixz="0" iyy="0.00583" iyz="0" izz="0.00583"/>
    </inertial>
    <!-- capsule r_scap_capsule: segment (-0.005 -0.05 -0.014) -> (-0.005 -0.17 -0.014), radius 0.06 -->
    <collision name="r_scap_capsule">
      <origin xyz="-0.005 -0.11 -0.014" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="r_uarm">
    <inertial>
      <origin xyz="0 0.065 0" rpy="0 0 0"/>
      <mass value="4.386"/>
      <inertia ixx="0.00656" ixy="0" ixz="0" iyy="0.00358" iyz="0" izz="0.00656"/>
    </inertial>
    <!-- capsule r_uarm_capsule: segment (0 0.02 0) -> (0 -0.09 0), radius 0.065 -->
    <collision name="r_uarm_capsule">
      <origin xyz="0 -0.035 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.065" length="0.11"/></geometry>
    </collision>
  </link>
  <link name="r_larm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.248"/>
      <inertia ixx="0.00265" ixy="0" ixz="0" iyy="0.00446" iyz="0" izz="0.00446"/>
    </inertial>
    <!-- capsule r_larm_capsule: segment (0 -0.04 -0.01) -> (0 -0.18 -0.01), radius 0.055 -->
    <collision name="r_larm_capsule">
      <origin xyz="0 -0.11 -0.01" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.055" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="r_ufarm">
    <inertial>
      <origin xyz="0.00015 0.08296 0.00037" rpy="0 0 0"/>
      <mass value="2.4798"/>
      <inertia ixx="0.012731" ixy="0" ixz="0" iyy="0.002857" iyz="0" izz="0.011948"/>
    </inertial>
    <!-- capsule r_ufarm_capsule: segment (0 0.18 0) -> (0 0.04 0), radius 0.055 -->
    <collision name="r_ufarm_capsule">
      <origin xyz="0 0.11 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.055" length="0.14"/></geometry>
    </collision>
  </link>
  <link name="r_lfarm">
    <inertial>
      <origin xyz="0.00017 -0.02515 0.00163" rpy="0 0 0"/>
      <mass value="0.648"/>
      <inertia ixx="0.000764" ixy="0" ixz="0" iyy="0.000429" iyz="0" izz="0.000825"/>
    </inertial>
  </link>
  <link name="r_hand">
    <inertial>
      <origin xyz="0.00016 -0.08159 0.00002" rpy="0 0 0"/>
      <mass value="0.5839"/>
      <inertia ixx="0.000388" ixy="0" ixz="0" iyy="0.000477" iyz="0" izz="0.000379"/>
    </inertial>
    <!-- capsule r_hand_capsule: segment (0 -0.03 0) -> (0 -0.13 0), radius 0.05 -->
    <collision name="r_hand_capsule">
      <origin xyz="0 -0.08 0" rpy="0 1.570796327 -1.570796327"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="r_situational_awareness_camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
  <link name="r_situational_awareness_camera_optical_frame">
  </link>
  <link name="l_situational_awareness_camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
    </inertial>
  </link>
  <link name="l_situational_awareness_camera_optical_frame">
  </link>
  <link name="hokuyo_link">
    <inertial>
      <origin xyz="0.032428 0.0004084 -0.0041835" rpy="0 0 0"/>
      <mass value="0.057654"/>
      <inertia ixx="3.7174E-05" ixy="4.9927E-08" ixz="1.1015E-05" iyy="4.2412E-05" iyz="-9.8165E-09" izz="4.167E-05"/>
    </inertial>
    <collision name="hokuyo_box">
      <origin xyz="0.01885 0 -0.02119" rpy="0 0 0"/>
      <geometry><box size="0.08 0.06 0.04238"/></geometry>
    </collision>
  </link>
  <link name="head_hokuyo_frame">
    <inertial>
      <origin xyz="0.042428 0.0004084 0.0108165" rpy="0 0 0"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="left_camera_frame">
    <inertial>
      <origin xyz="-0.075493 0.035033383 0.02574" rpy="0 0 0"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="left_camera_optical_frame">
  </link>
  <link name="right_camera_frame">
    <inertial>
      <origin xyz="-0.075493 -0.034966617 0.02574" rpy="0 0 0"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="right_camera_optical_frame">
  </link>
  <link name="center_top_led_frame">
    <inertial>
      <origin xyz="-0.064243 0.000033383 0.03824" rpy="0 0 0"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="center_bottom_led_frame">
    <inertial>
      <origin xyz="-0.064243 0.000033383 0.01224" rpy="0 0 0"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="left_led_frame">
    <inertial>
      <origin xyz="-0.089923 0.074553383 0.078086" rpy="0 -0.15 0.53"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="right_led_frame">
    <inertial>
      <origin xyz="-0.089923 -0.074486617 0.07908" rpy="0 -0.15 -0.53"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <link name="head_imu_link">
    <inertial>
      <origin xyz="-0.122993 0.035033383 0.02774" rpy="0 0 0"/>
      <mass value="1e-5"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <!-- frame links (massless) -->
  <link name="l_sole">
  </link>
  <link name="l_sole_front_left">
  </link>
  <link name="l_sole_front_right">
  </link>
  <link name="l_sole_back_left">
  </link>
  <link name="l_sole_back_right">
  </link>
  <link name="r_sole">
  </link>
  <link name="r_sole_front_left">
  </link>
  <link name="r_sole_front_right">
  </link>
  <link name="r_sole_back_left">
  </link>
  <link name="r_sole_back_right">
  </link>
  <link name="l_palm">
  </link>
  <link name="r_palm">
  </link>

  <!-- actuated joints, in model order -->
  <joint name="back_bkz" type="revolute">
    <origin xyz="-0.0125 0 0" rpy="0 0 0"/>
    <parent link="pelvis"/>
    <child link="ltorso"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.663225" upper="0.663225" effort="106" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="back_bky" type="revolute">
    <origin xyz="0 0 0.162" rpy="0 0 0"/>
    <parent link="ltorso"/>
    <child link="mtorso"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.219388" upper="0.538783" effort="445" velocity="9"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="back_bkx" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="mtorso"/>
    <child link="utorso"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.523599" effort="300" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="neck_ry" type="revolute">
    <origin xyz="0.2546 0 0.6215" rpy="0 0 0"/>
    <parent link="utorso"/>
    <child link="head"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.602139" upper="1.14319" effort="25" velocity="6.28"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_hpz" type="revolute">
    <origin xyz="0 0.089 0" rpy="0 0 0"/>
    <parent link="pelvis"/>
    <child link="l_uglut"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.174358" upper="0.786794" effort="275" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_hpx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_uglut"/>
    <child link="l_lglut"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.523599" effort="530" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_hpy" type="revolute">
    <origin xyz="0.05 0.0225 -0.066" rpy="0 0 0"/>
    <parent link="l_lglut"/>
    <child link="l_uleg"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.61234" upper="0.65764" effort="840" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_kny" type="revolute">
    <origin xyz="-0.05 0 -0.374" rpy="0 0 0"/>
    <parent link="l_uleg"/>
    <child link="l_lleg"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.35637" effort="890" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_aky" type="revolute">
    <origin xyz="0 0 -0.422" rpy="0 0 0"/>
    <parent link="l_lleg"/>
    <child link="l_talus"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="740" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_leg_akx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_talus"/>
    <child link="l_foot"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="360" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_hpz" type="revolute">
    <origin xyz="0 -0.089 0" rpy="0 0 0"/>
    <parent link="pelvis"/>
    <child link="r_uglut"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.786794" upper="0.174358" effort="275" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_hpx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_uglut"/>
    <child link="r_lglut"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.523599" effort="530" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_hpy" type="revolute">
    <origin xyz="0.05 -0.0225 -0.066" rpy="0 0 0"/>
    <parent link="r_lglut"/>
    <child link="r_uleg"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.61234" upper="0.65764" effort="840" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_kny" type="revolute">
    <origin xyz="-0.05 0 -0.374" rpy="0 0 0"/>
    <parent link="r_uleg"/>
    <child link="r_lleg"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.35637" effort="890" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_aky" type="revolute">
    <origin xyz="0 0 -0.422" rpy="0 0 0"/>
    <parent link="r_lleg"/>
    <child link="r_talus"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="740" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_leg_akx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_talus"/>
    <child link="r_foot"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="360" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_shz" type="revolute">
    <origin xyz="0.1406 0.2256 0.4776" rpy="0 0 3.14159265359"/>
    <parent link="utorso"/>
    <child link="l_clav"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="0.785398" effort="87" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_shx" type="revolute">
    <origin xyz="0 -0.11 -0.245" rpy="0 0 0"/>
    <parent link="l_clav"/>
    <child link="l_scap"/>
    <axis xyz="-1.0 -0.0 -0.0"/>
    <limit lower="-1.5708" upper="1.5708" effort="99" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_ely" type="revolute">
    <origin xyz="0 -0.187 -0.016" rpy="0 0 0"/>
    <parent link="l_scap"/>
    <child link="l_uarm"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <limit lower="0" upper="3.14159" effort="63" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_elx" type="revolute">
    <origin xyz="0 -0.119 0.0092" rpy="0 0 0"/>
    <parent link="l_uarm"/>
    <child link="l_larm"/>
    <axis xyz="-1.0 -0.0 -0.0"/>
    <limit lower="0" upper="2.35619" effort="112" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_wry" type="revolute">
    <origin xyz="0 -0.29955 -0.00921" rpy="0 3.14159265359 0"/>
    <parent link="l_larm"/>
    <child link="l_ufarm"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <limit lower="-3.011" upper="3.011" effort="25" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_wrx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="l_ufarm"/>
    <child link="l_lfarm"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.7628" upper="1.7628" effort="25" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="l_arm_wry2" type="revolute">
    <origin xyz="0 0 0" rpy="0 3.14159265359 0"/>
    <parent link="l_lfarm"/>
    <child link="l_hand"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9671" upper="2.9671" effort="25" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_shz" type="revolute">
    <origin xyz="0.1406 -0.2256 0.4776" rpy="0 0 0"/>
    <parent link="utorso"/>
    <child link="r_clav"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="1.5708" effort="87" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_shx" type="revolute">
    <origin xyz="0 -0.11 -0.245" rpy="0 0 0"/>
    <parent link="r_clav"/>
    <child link="r_scap"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="99" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_ely" type="revolute">
    <origin xyz="0 -0.187 -0.016" rpy="0 0 0"/>
    <parent link="r_scap"/>
    <child link="r_uarm"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="3.14159" effort="63" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_elx" type="revolute">
    <origin xyz="0 -0.119 0.0092" rpy="0 0 0"/>
    <parent link="r_uarm"/>
    <child link="r_larm"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.35619" upper="0" effort="112" velocity="12"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_wry" type="revolute">
    <origin xyz="0 -0.29955 -0.00921" rpy="0 0 0"/>
    <parent link="r_larm"/>
    <child link="r_ufarm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.011" upper="3.011" effort="25" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_wrx" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_ufarm"/>
    <child link="r_lfarm"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.7628" upper="1.7628" effort="25" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_arm_wry2" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="r_lfarm"/>
    <child link="r_hand"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9671" upper="2.9671" effort="25" velocity="10"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>

  <!-- fixed joints: drcsim cameras, the merged multisense head, the added frames -->
  <joint name="r_situational_awareness_camera_joint" type="fixed">
    <origin xyz="0.155 -0.121 0.785" rpy="0 0 -1.309"/>
    <parent link="utorso"/>
    <child link="r_situational_awareness_camera_link"/>
  </joint>
  <joint name="r_situational_awareness_camera_optical_frame_joint" type="fixed">
    <origin xyz="0 0 0" rpy="-1.5708 0.0 -1.5708"/>
    <parent link="r_situational_awareness_camera_link"/>
    <child link="r_situational_awareness_camera_optical_frame"/>
  </joint>
  <joint name="l_situational_awareness_camera_joint" type="fixed">
    <origin xyz="0.155 0.121 0.785" rpy="0 0 1.309"/>
    <parent link="utorso"/>
    <child link="l_situational_awareness_camera_link"/>
  </joint>
  <joint name="l_situational_awareness_camera_optical_frame_joint" type="fixed">
    <origin xyz="0 0 0" rpy="-1.5708 0.0 -1.5708"/>
    <parent link="l_situational_awareness_camera_link"/>
    <child link="l_situational_awareness_camera_optical_frame"/>
  </joint>
  <!-- multisense lidar spindle: continuous in drcsim, fixed here (at angle 0) -->
  <joint name="hokuyo_joint" type="fixed">
    <origin xyz="-0.0446 0 0.0880" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="hokuyo_link"/>
  </joint>
  <joint name="head_hokuyo_joint" type="fixed">
    <origin xyz="0.03 0 0.015" rpy="0 0 0"/>
    <parent link="hokuyo_link"/>
    <child link="head_hokuyo_frame"/>
  </joint>
  <joint name="left_camera_frame_joint" type="fixed">
    <origin xyz="0.0 0.035 -0.002" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="left_camera_frame"/>
  </joint>
  <joint name="left_camera_optical_frame_joint" type="fixed">
    <origin xyz="0 0 0" rpy="-1.5708 0.0 -1.5708"/>
    <parent link="left_camera_frame"/>
    <child link="left_camera_optical_frame"/>
  </joint>
  <joint name="right_camera_frame_joint" type="fixed">
    <origin xyz="0.0 -0.035 -0.002" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="right_camera_frame"/>
  </joint>
  <joint name="right_camera_optical_frame_joint" type="fixed">
    <origin xyz="0 0 0" rpy="-1.5708 0.0 -1.5708"/>
    <parent link="right_camera_frame"/>
    <child link="right_camera_optical_frame"/>
  </joint>
  <joint name="center_top_led_frame_joint" type="fixed">
    <origin xyz="0.01125 0.0 0.0105" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="center_top_led_frame"/>
  </joint>
  <joint name="center_bottom_led_frame_joint" type="fixed">
    <origin xyz="0.01125 0.0 -0.0155" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="center_bottom_led_frame"/>
  </joint>
  <joint name="left_led_frame_joint" type="fixed">
    <origin xyz="-0.01443 0.07452 0.050346" rpy="0 -0.15 0.53"/>
    <parent link="head"/>
    <child link="left_led_frame"/>
  </joint>
  <joint name="right_led_frame_joint" type="fixed">
    <origin xyz="-0.01443 -0.07452 0.050346" rpy="0 -0.15 -0.53"/>
    <parent link="head"/>
    <child link="right_led_frame"/>
  </joint>
  <joint name="head_imu_joint" type="fixed">
    <origin xyz="-0.0475 0.035 0.0" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="head_imu_link"/>
  </joint>
  <joint name="l_sole_joint" type="fixed">
    <origin xyz="0.04 0 -0.0741" rpy="0 0 0"/>
    <parent link="l_foot"/>
    <child link="l_sole"/>
  </joint>
  <joint name="l_sole_front_left_joint" type="fixed">
    <origin xyz="0.13 0.067 0" rpy="0 0 0"/>
    <parent link="l_sole"/>
    <child link="l_sole_front_left"/>
  </joint>
  <joint name="l_sole_front_right_joint" type="fixed">
    <origin xyz="0.13 -0.067 0" rpy="0 0 0"/>
    <parent link="l_sole"/>
    <child link="l_sole_front_right"/>
  </joint>
  <joint name="l_sole_back_left_joint" type="fixed">
    <origin xyz="-0.13 0.067 0" rpy="0 0 0"/>
    <parent link="l_sole"/>
    <child link="l_sole_back_left"/>
  </joint>
  <joint name="l_sole_back_right_joint" type="fixed">
    <origin xyz="-0.13 -0.067 0" rpy="0 0 0"/>
    <parent link="l_sole"/>
    <child link="l_sole_back_right"/>
  </joint>
  <joint name="r_sole_joint" type="fixed">
    <origin xyz="0.04 0 -0.0741" rpy="0 0 0"/>
    <parent link="r_foot"/>
    <child link="r_sole"/>
  </joint>
  <joint name="r_sole_front_left_joint" type="fixed">
    <origin xyz="0.13 0.067 0" rpy="0 0 0"/>
    <parent link="r_sole"/>
    <child link="r_sole_front_left"/>
  </joint>
  <joint name="r_sole_front_right_joint" type="fixed">
    <origin xyz="0.13 -0.067 0" rpy="0 0 0"/>
    <parent link="r_sole"/>
    <child link="r_sole_front_right"/>
  </joint>
  <joint name="r_sole_back_left_joint" type="fixed">
    <origin xyz="-0.13 0.067 0" rpy="0 0 0"/>
    <parent link="r_sole"/>
    <child link="r_sole_back_left"/>
  </joint>
  <joint name="r_sole_back_right_joint" type="fixed">
    <origin xyz="-0.13 -0.067 0" rpy="0 0 0"/>
    <parent link="r_sole"/>
    <child link="r_sole_back_right"/>
  </joint>
  <joint name="l_palm_joint" type="fixed">
    <origin xyz="0 -0.1 0" rpy="0 0 0"/>
    <parent link="l_hand"/>
    <child link="l_palm"/>
  </joint>
  <joint name="r_palm_joint" type="fixed">
    <origin xyz="0 -0.1 0" rpy="0 0 0"/>
    <parent link="r_hand"/>
    <child link="r_palm"/>
  </joint>
</robot>
