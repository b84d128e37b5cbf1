<?xml version="1.0"?>
<!--
A hold-down toggle clamp seen from the side, about 31 cm long: a base with two pivot posts, the
clamping arm with its spindle, a short connecting link and the handle. The handle's pivot on the
base is a Drake <loop_joint> (written with a nested <origin>), closing the four-bar: one degree of
freedom. Motion plane x-y.
-->
<robot name="toggle_clamp">
  <material name="steel"><color rgba="0.5 0.52 0.55 1"/></material>
  <material name="grip"><color rgba="0.8 0.2 0.1 1"/></material>

  <link name="base">
    <collision>
      <origin xyz="0.06000 0.00000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.14500 0.02500 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.06000 0.00000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.14500 0.02500 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.03000 0.02000 0" rpy="0 0 1.570796"/>
      <geometry><box size="0.05200 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03000 0.02000 0" rpy="0 0 1.570796"/>
      <geometry><box size="0.05200 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.08000 0.02000 0" rpy="0 0 1.570796"/>
      <geometry><box size="0.05200 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08000 0.02000 0" rpy="0 0 1.570796"/>
      <geometry><box size="0.05200 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="arm">
    <collision>
      <origin xyz="-0.07000 0.00250 0" rpy="0 0 3.105894"/>
      <geometry><box size="0.15409 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.07000 0.00250 0" rpy="0 0 3.105894"/>
      <geometry><box size="0.15409 0.01400 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.00750 0.01500 0" rpy="0 0 1.107149"/>
      <geometry><box size="0.04554 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00750 0.01500 0" rpy="0 0 1.107149"/>
      <geometry><box size="0.04554 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="-0.13000 -0.01500 0" rpy="0 0 -1.570796"/>
      <geometry><box size="0.04900 0.00900 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.13000 -0.01500 0" rpy="0 0 -1.570796"/>
      <geometry><box size="0.04900 0.00900 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="link">
    <collision>
      <origin xyz="0.02750 0.00250 0" rpy="0 0 0.090660"/>
      <geometry><box size="0.06523 0.01000 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02750 0.00250 0" rpy="0 0 0.090660"/>
      <geometry><box size="0.06523 0.01000 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="handle">
    <collision>
      <origin xyz="-0.01000 -0.01750 0" rpy="0 0 1.051650"/>
      <geometry><box size="0.05231 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.01000 -0.01750 0" rpy="0 0 1.051650"/>
      <geometry><box size="0.05231 0.01200 0.008"/></geometry>
      <material name="grip"/>
    </visual>
    <collision>
      <origin xyz="0.05000 0.02750 0" rpy="0 0 0.502843"/>
      <geometry><box size="0.13213 0.01800 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.05000 0.02750 0" rpy="0 0 0.502843"/>
      <geometry><box size="0.13213 0.01800 0.008"/></geometry>
      <material name="grip"/>
    </visual>
  </link>
  <joint name="arm_pivot" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0.03000 0.04000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="10" velocity="1"/>
  </joint>
  <joint name="link_pin" type="revolute">
    <parent link="arm"/>
    <child link="link"/>
    <origin xyz="0.01500 0.03000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="10" velocity="1"/>
  </joint>
  <joint name="handle_pin" type="revolute">
    <parent link="link"/>
    <child link="handle"/>
    <origin xyz="0.05500 0.00500 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="10" velocity="1"/>
  </joint>
  <loop_joint name="handle_pivot" type="continuous">
    <axis xyz="0 0 1"/>
    <link1 link="handle" xyz="-0.02000 -0.03500 0" rpy="0 0 0"/>
    <link2 link="base">
      <origin xyz="0.08000 0.04000 0" rpy="0 0 0"/>
    </link2>
  </loop_joint>
</robot>
