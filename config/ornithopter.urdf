<?xml version="1.0"?>
<!--
  Ornithopter: kinematic and visual description for robot_state_publisher and RViz.

  Frames (REP-103, SI, radians):
    base_link            body frame at the CG, x forward, y left, z up.
                         The body publishes odom -> base_link on /tf.
    {side}_inner         inner wing section; origin on the root hinge, at the leading edge.
    {side}_outer         outer wing section; origin on the mid hinge, at the leading edge.
  Joints (published on /tf by the motor node of each side, from the flow bond):
    {side}_root_joint    base_link -> {side}_inner, angle gamma1, axis body x.
    {side}_mid_joint     {side}_inner -> {side}_outer, angle gamma2 (relative), axis x.
  The right wing's axes are -x, so a positive angle moves either wing up, as in the bonds.

  Dimensions are the defaults of config/ornithopter.yaml (tests/static/test_urdf.py checks
  them against that file):
    wing.leading_edge_ahead_of_cg_m = 0.02   root hinge x (d of eq 52)
    wing.root_offset_m              = 0.03   root hinge |y|
    wing.inner_length_m  L1         = 0.25   mid hinge at |y| = L1 in the inner frame
    wing.outer_length_m  L2         = 0.25
    wing.inner_chord_m              = 0.2
    wing.outer_chords_m             = 0.2 0.25 0.2 0.15 0.1  (five spans of L2/5, root to tip)
    tail.arm_m                      = 0.3    tail plate centred 0.3 m behind the CG
    tail.area_m2                    = 0.008  drawn as 0.08 m chord x 0.1 m span
  The leading edge is the elastic axis (docs/model.md "Wing geometry"): every section is drawn from its joint's
  x = 0 aft by its chord. Plates are 3 mm thick. The fuselage box is illustrative only.

  No <inertial> elements: this file describes geometry for display. Masses and inertias
  live only in config/ornithopter.yaml, which the physics nodes read, so that no number is
  kept in two places.

  Joint limits are not enforced by anything in the suite (robot_state_publisher ignores
  them; URDF requires them on revolute joints). They cover every motion the configuration
  schema admits in harmonic mode: |gamma1| <= kinematics.amplitude_inner_deg <= 80 deg
  < 90 deg; |gamma2| <= |kinematics.fold_deg| + amplitude_outer_deg <= 160 deg < 180 deg;
  rates |dgamma_i/dt| <= A_i * 2 pi f <= (80 deg = 1.396 rad) * 2 pi * 100 Hz = 877 rad/s
  < 1000 rad/s. The effort bound 100 N m is a placeholder far above any hinge moment.
-->
<robot name="ornithopter">
  <material name="fuselage">
    <color rgba="0.55 0.55 0.6 1.0"/>
  </material>
  <material name="inner_section">
    <color rgba="0.15 0.45 0.85 0.9"/>
  </material>
  <material name="outer_section">
    <color rgba="0.45 0.75 1.0 0.9"/>
  </material>
  <material name="tail">
    <color rgba="0.85 0.45 0.15 0.9"/>
  </material>

  <link name="base_link">
    <!-- Fuselage: nose 0.06 m ahead of the CG, tail end 0.30 m behind, 0.06 m wide
         (twice wing.root_offset_m), 0.04 m high. -->
    <visual>
      <origin xyz="-0.12 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.36 0.06 0.04"/>
      </geometry>
      <material name="fuselage"/>
    </visual>
    <!-- Horizontal tail: area 0.08 m x 0.1 m = 0.008 m^2, centred tail.arm_m behind. -->
    <visual>
      <origin xyz="-0.3 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.08 0.1 0.003"/>
      </geometry>
      <material name="tail"/>
    </visual>
  </link>

  <!-- ===================== left wing (+y) ===================== -->
  <link name="left_inner">
    <!-- chord 0.2 m aft of the leading edge, span L1 = 0.25 m outboard (+y) -->
    <visual>
      <origin xyz="-0.1 0.125 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.25 0.003"/>
      </geometry>
      <material name="inner_section"/>
    </visual>
  </link>

  <link name="left_outer">
    <!-- five spans of L2/5 = 0.05 m with chords 0.2, 0.25, 0.2, 0.15, 0.1 m -->
    <visual>
      <origin xyz="-0.1 0.025 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.125 0.075 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.25 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.1 0.125 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.075 0.175 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.15 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.05 0.225 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.1 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
  </link>

  <joint name="left_root_joint" type="revolute">
    <parent link="base_link"/>
    <child link="left_inner"/>
    <origin xyz="0.02 0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="100" velocity="1000"/>
  </joint>

  <joint name="left_mid_joint" type="revolute">
    <parent link="left_inner"/>
    <child link="left_outer"/>
    <origin xyz="0 0.25 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="1000"/>
  </joint>

  <!-- ===================== right wing (-y), mirrored ===================== -->
  <link name="right_inner">
    <visual>
      <origin xyz="-0.1 -0.125 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.25 0.003"/>
      </geometry>
      <material name="inner_section"/>
    </visual>
  </link>

  <link name="right_outer">
    <visual>
      <origin xyz="-0.1 -0.025 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.125 -0.075 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.25 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.1 -0.125 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.2 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.075 -0.175 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.15 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
    <visual>
      <origin xyz="-0.05 -0.225 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.1 0.05 0.003"/>
      </geometry>
      <material name="outer_section"/>
    </visual>
  </link>

  <joint name="right_root_joint" type="revolute">
    <parent link="base_link"/>
    <child link="right_inner"/>
    <origin xyz="0.02 -0.03 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="100" velocity="1000"/>
  </joint>

  <joint name="right_mid_joint" type="revolute">
    <parent link="right_inner"/>
    <child link="right_outer"/>
    <origin xyz="0 -0.25 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="1000"/>
  </joint>
</robot>
