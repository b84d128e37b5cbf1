<?xml version="1.0"?>
<!--
Locking (Vise-Grip style) pliers seen flat, about 23 cm long: the fixed jaw and upper handle are one
body; the movable jaw turns on the front rivet, the lower handle on the jaw's tab, and a toggle link
runs from the lower handle to the adjusting screw in the upper handle. The toggle's screw end is a
Drake <loop_joint>, so the four bodies form a four-bar with one degree of freedom. Motion plane x-y.
-->
<robot name="locking_pliers">
  <material name="steel"><color rgba="0.5 0.52 0.55 1"/></material>
  <material name="grip"><color rgba="0.8 0.2 0.1 1"/></material>

  <link name="frame">
    <collision>
      <origin xyz="-0.03000 0.01100 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.07600 0.01600 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.03000 0.01100 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.07600 0.01600 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.08500 0.01400 0" rpy="0 0 0.070471"/>
      <geometry><box size="0.19042 0.02000 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08500 0.01400 0" rpy="0 0 0.070471"/>
      <geometry><box size="0.19042 0.02000 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.17500 0.02000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.17500 0.02000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="jaw">
    <collision>
      <origin xyz="-0.03000 -0.00900 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.07400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.03000 -0.00900 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.07400 0.01400 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.00600 -0.01500 0" rpy="0 0 -1.190290"/>
      <geometry><box size="0.04431 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00600 -0.01500 0" rpy="0 0 -1.190290"/>
      <geometry><box size="0.04431 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="handle">
    <collision>
      <origin xyz="0.07900 -0.00750 0" rpy="0 0 -0.094653"/>
      <geometry><box size="0.17671 0.01800 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.07900 -0.00750 0" rpy="0 0 -0.094653"/>
      <geometry><box size="0.17671 0.01800 0.008"/></geometry>
      <material name="grip"/>
    </visual>
  </link>
  <link name="toggle">
    <collision>
      <origin xyz="0.02500 0.02350 0" rpy="0 0 0.754480"/>
      <geometry><box size="0.07762 0.00900 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02500 0.02350 0" rpy="0 0 0.754480"/>
      <geometry><box size="0.07762 0.00900 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="jaw_pivot" type="revolute">
    <parent link="frame"/>
    <child link="jaw"/>
    <origin xyz="0.00000 0.00000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <joint name="handle_pivot" type="revolute">
    <parent link="jaw"/>
    <child link="handle"/>
    <origin xyz="0.01200 -0.03000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <joint name="toggle_pivot" type="revolute">
    <parent link="handle"/>
    <child link="toggle"/>
    <origin xyz="0.03800 -0.00500 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <loop_joint name="toggle_screw" type="continuous">
    <axis xyz="0 0 1"/>
    <link1 link="toggle" xyz="0.05000 0.04700 0" rpy="0 0 0"/>
    <link2 link="frame" xyz="0.10000 0.01200 0" rpy="0 0 0"/>
  </loop_joint>
</robot>
