<?xml version="1.0"?>
<!--
A slider-crank (a small engine or pump mechanism) seen flat, about 22 cm long: the frame with its
crank bearing and guide rail, a 4 cm crank at 60 degrees, an 11 cm connecting rod and the piston.
The piston's guide is a prismatic Drake <loop_joint> along x, closing the loop: one degree of
freedom. Motion plane x-y.
-->
<robot name="slider_crank">
  <material name="steel"><color rgba="0.5 0.52 0.55 1"/></material>
  <material name="grip"><color rgba="0.8 0.2 0.1 1"/></material>

  <link name="frame">
    <collision>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.01000 -0.01500 0" rpy="0 0 -0.982794"/>
      <geometry><box size="0.04806 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01000 -0.01500 0" rpy="0 0 -0.982794"/>
      <geometry><box size="0.04806 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.11000 -0.03000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.19200 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.11000 -0.03000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.19200 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="crank">
    <collision>
      <origin xyz="0.01000 0.01732 0" rpy="0 0 1.047198"/>
      <geometry><box size="0.05200 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01000 0.01732 0" rpy="0 0 1.047198"/>
      <geometry><box size="0.05200 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="rod">
    <collision>
      <origin xyz="0.05220 -0.01732 0" rpy="0 0 -0.320371"/>
      <geometry><box size="0.12000 0.01000 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.05220 -0.01732 0" rpy="0 0 -0.320371"/>
      <geometry><box size="0.12000 0.01000 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="piston">
    <collision>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.06000 0.03000 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.06000 0.03000 0.008"/></geometry>
      <material name="grip"/>
    </visual>
  </link>
  <joint name="crank_pin" type="revolute">
    <parent link="frame"/>
    <child link="crank"/>
    <origin xyz="0.00000 0.00000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="1"/>
  </joint>
  <joint name="crank_rod" type="revolute">
    <parent link="crank"/>
    <child link="rod"/>
    <origin xyz="0.02000 0.03464 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist_pin" type="revolute">
    <parent link="rod"/>
    <child link="piston"/>
    <origin xyz="0.10440 -0.03464 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="1"/>
  </joint>
  <loop_joint name="guide" type="prismatic">
    <axis xyz="1 0 0"/>
    <link1 link="frame" xyz="0.12440 0.00000 0" rpy="0 0 0"/>
    <link2 link="piston" xyz="0.00000 0.00000 0" rpy="0 0 0"/>
  </loop_joint>
</robot>
