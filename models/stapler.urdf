<?xml version="1.0"?>
<!--
Desktop stapler seen from the side, 16 cm long, about 4.5 cm high when closed; proportions of a
typical full-strip office stapler (base 16 x 1.2 cm, hinge block at the rear, arm 16 x 2 cm).
Motion plane x-y (x forward, y up). Root = base (long plate + rear hinge block + anvil plate),
arm hinged at the rear (revolute about z), opened 0.25 rad at joint value 0 (-0.25 closes it,
about +2.9 lays it open flat for tacking).
-->
<robot name="stapler">
  <material name="base_black"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="arm_grey"><color rgba="0.6 0.6 0.62 1"/></material>

  <!-- ===== body 'base': base (root; frame at the rear bottom corner) ===== -->
  <!-- base plate 16 x 1.2 cm -->
  <link name="base">
    <collision>
      <origin xyz="0.08 0.006 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.012 0.05"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08 0.006 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.012 0.05"/></geometry>
      <material name="base_black"/>
    </visual>
  </link>
  <!-- rear hinge block 3.2 x 2 cm -->
  <link name="base_block">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.02 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.02 0.04"/></geometry>
      <material name="base_black"/>
    </visual>
  </link>
  <joint name="base_block_fixed" type="fixed">
    <parent link="base"/>
    <child link="base_block"/>
    <origin xyz="0.016 0.02 0" rpy="0 0 0"/>
  </joint>
  <!-- raised anvil plate at the front -->
  <link name="base_anvil">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.005 0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.005 0.03"/></geometry>
      <material name="base_black"/>
    </visual>
  </link>
  <joint name="base_anvil_fixed" type="fixed">
    <parent link="base"/>
    <child link="base_anvil"/>
    <origin xyz="0.137 0.0125 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body 'arm': arm (magazine + cover), hinged at the rear ===== -->
  <!-- magazine and top cover, 16 x 1.8 cm -->
  <link name="arm">
    <collision>
      <origin xyz="0.068 -0.003 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.018 0.035"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.068 -0.003 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.018 0.035"/></geometry>
      <material name="arm_grey"/>
    </visual>
  </link>
  <!-- hinge knuckle -->
  <link name="arm_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.04"/></geometry>
      <material name="arm_grey"/>
    </visual>
  </link>
  <joint name="arm_knuckle_fixed" type="fixed">
    <parent link="arm"/>
    <child link="arm_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- stapling head under the front -->
  <link name="arm_head">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.028 0.008 0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.028 0.008 0.03"/></geometry>
      <material name="arm_grey"/>
    </visual>
  </link>
  <joint name="arm_head_fixed" type="fixed">
    <parent link="arm"/>
    <child link="arm_head"/>
    <origin xyz="0.132 -0.014 0" rpy="0 0 0"/>
  </joint>
  <!-- rounded nose of the cover -->
  <link name="arm_nose">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.035"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.035"/></geometry>
      <material name="arm_grey"/>
    </visual>
  </link>
  <joint name="arm_nose_fixed" type="fixed">
    <parent link="arm"/>
    <child link="arm_nose"/>
    <origin xyz="0.148 -0.003 0" rpy="0 0 0"/>
  </joint>

  <!-- rear hinge pin at the top of the block; opened 0.25 rad -->
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0.016 0.034 0" rpy="0 0 0.25"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="2.9" effort="10" velocity="3"/>
  </joint>
</robot>
