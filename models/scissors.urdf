<?xml version="1.0"?>
<!--
Office scissors, about 21 cm long (blade 11 cm from the pivot, handle with finger loops 10 cm),
proportions of a typical 8-inch (20 cm) office/paper scissors: 1.5 cm wide blades, thumb loop about
3.6 x 1.8 cm inside, finger loop about 4.2 x 2.0 cm inside (rings with a hole, walls 7.6 mm). Seen flat, motion plane x-y.
Two blades cross at the pivot screw (revolute joint about z); joint value 0 is opened 0.4 rad
(set by the joint origin yaw); -0.4 closes them. Each blade = stepped blade + boss + shank + ring.
-->
<robot name="scissors">
  <material name="steel"><color rgba="0.75 0.77 0.8 1"/></material>

  <!-- ===== body 'blade_a': lower blade with the thumb loop (root; frame at the pivot) ===== -->
  <!-- blade root 7.5 x 1.5 cm, cutting edge on top -->
  <link name="blade_a">
    <collision>
      <origin xyz="0.0375 -0.0035 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.015 0.002"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0375 -0.0035 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.015 0.002"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- narrower blade tip -->
  <link name="blade_a_tip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.042 0.009 0.002"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.042 0.009 0.002"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_a_tip_fixed" type="fixed">
    <parent link="blade_a"/>
    <child link="blade_a_tip"/>
    <origin xyz="0.091 -0.0005 0" rpy="0 0 0"/>
  </joint>
  <!-- pivot screw boss -->
  <link name="blade_a_boss">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.004"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.004"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_a_boss_fixed" type="fixed">
    <parent link="blade_a"/>
    <child link="blade_a_boss"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- shank from the pivot to the loop -->
  <link name="blade_a_shank">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05727 0.011 0.005"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05727 0.011 0.005"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_a_shank_fixed" type="fixed">
    <parent link="blade_a"/>
    <child link="blade_a_shank"/>
    <origin xyz="-0.026 0.006 0" rpy="0 0 2.9304993"/>
  </joint>
  <!-- finger loop: 4 capsules round a 4.4 x 2.6 cm centre-line rectangle (a ring with a hole) -->
  <link name="blade_a_loop">
    <collision>
      <origin xyz="0 -0.013 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0038" length="0.044"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.013 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0038" length="0.044"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.022 0 0" rpy="0 1.5707963 1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.026"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.022 0 0" rpy="0 1.5707963 1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.026"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0.013 0" rpy="0 1.5707963 3.1415927"/>
      <geometry><capsule radius="0.0038" length="0.044"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.013 0" rpy="0 1.5707963 3.1415927"/>
      <geometry><capsule radius="0.0038" length="0.044"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="-0.022 0 0" rpy="0 1.5707963 -1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.026"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.022 0 0" rpy="0 1.5707963 -1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.026"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_a_loop_fixed" type="fixed">
    <parent link="blade_a"/>
    <child link="blade_a_loop"/>
    <origin xyz="-0.075 0.02 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body 'blade_b': upper blade with the larger finger loop (mirror image of blade_a) ===== -->
  <!-- blade root 7.5 x 1.5 cm, cutting edge on top -->
  <link name="blade_b">
    <collision>
      <origin xyz="0.0375 0.0035 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.015 0.002"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0375 0.0035 0" rpy="0 0 0"/>
      <geometry><box size="0.075 0.015 0.002"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- narrower blade tip -->
  <link name="blade_b_tip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.042 0.009 0.002"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.042 0.009 0.002"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_b_tip_fixed" type="fixed">
    <parent link="blade_b"/>
    <child link="blade_b_tip"/>
    <origin xyz="0.091 0.0005 0" rpy="0 0 0"/>
  </joint>
  <!-- pivot screw boss -->
  <link name="blade_b_boss">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.004"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.004"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_b_boss_fixed" type="fixed">
    <parent link="blade_b"/>
    <child link="blade_b_boss"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- shank from the pivot to the loop -->
  <link name="blade_b_shank">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05727 0.011 0.005"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05727 0.011 0.005"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_b_shank_fixed" type="fixed">
    <parent link="blade_b"/>
    <child link="blade_b_shank"/>
    <origin xyz="-0.026 -0.006 0" rpy="0 0 -2.9304993"/>
  </joint>
  <!-- finger loop: 4 capsules round a 5 x 2.8 cm centre-line rectangle (a ring with a hole) -->
  <link name="blade_b_loop">
    <collision>
      <origin xyz="0 0.014 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0038" length="0.05"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.014 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0038" length="0.05"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 1.5707963 -1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.028"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.5707963 -1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.028"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 -0.014 0" rpy="0 1.5707963 -3.1415927"/>
      <geometry><capsule radius="0.0038" length="0.05"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.014 0" rpy="0 1.5707963 -3.1415927"/>
      <geometry><capsule radius="0.0038" length="0.05"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="-0.025 0 0" rpy="0 1.5707963 1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.028"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.025 0 0" rpy="0 1.5707963 1.5707963"/>
      <geometry><capsule radius="0.0038" length="0.028"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="blade_b_loop_fixed" type="fixed">
    <parent link="blade_b"/>
    <child link="blade_b_loop"/>
    <origin xyz="-0.075 -0.02 0" rpy="0 0 0"/>
  </joint>

  <!-- pivot screw; default opening 0.4 rad, closed at -0.4 -->
  <joint name="pivot" type="revolute">
    <parent link="blade_a"/>
    <child link="blade_b"/>
    <origin xyz="0 0 0.003" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.45" upper="0.9" effort="10" velocity="3"/>
  </joint>
</robot>
