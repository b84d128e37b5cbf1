<?xml version="1.0"?>
<!--
Combination (lineman's) pliers seen flat, about 18 cm long (jaws 6.4 cm, handles 12 cm from the
pivot); proportions of typical 7-inch (180 mm) combination pliers, grips 1.8 cm thick.
Motion plane x-y. Two halves cross at the pivot rivet (revolute about z); joint value 0 opens
the jaws 0.3 rad (joint origin yaw), -0.3 closes them. Each half = jaw + nose + boss + neck + grip.
-->
<robot name="pliers">
  <material name="steel"><color rgba="0.5 0.52 0.55 1"/></material>
  <material name="grip_blue"><color rgba="0.1 0.3 0.8 1"/></material>

  <!-- ===== body 'half_a': lower jaw with the upper handle (root; frame at the pivot) ===== -->
  <!-- jaw 5 x 1.2 cm, gripping face on top -->
  <link name="half_a">
    <collision>
      <origin xyz="0.025 -0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.012 0.009"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.025 -0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.012 0.009"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <!-- tapered jaw nose -->
  <link name="half_a_nose">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.019 0.007 0.007"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.019 0.007 0.007"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="half_a_nose_fixed" type="fixed">
    <parent link="half_a"/>
    <child link="half_a_nose"/>
    <origin xyz="0.0545 -0.0015 0" rpy="0 0 0"/>
  </joint>
  <!-- pivot boss -->
  <link name="half_a_boss">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.013" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.013" length="0.01"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="half_a_boss_fixed" type="fixed">
    <parent link="half_a"/>
    <child link="half_a_boss"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- steel handle neck -->
  <link name="half_a_neck">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.007" length="0.05277"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.007" length="0.05277"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="half_a_neck_fixed" type="fixed">
    <parent link="half_a"/>
    <child link="half_a_neck"/>
    <origin xyz="-0.034 0.0075 0" rpy="0 0 2.9702135"/>
  </joint>
  <!-- plastic-sleeved grip -->
  <link name="half_a_grip">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.05304"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.05304"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="half_a_grip_fixed" type="fixed">
    <parent link="half_a"/>
    <child link="half_a_grip"/>
    <origin xyz="-0.0865 0.011 0" rpy="0 0 -3.1038747"/>
  </joint>

  <!-- ===== body 'half_b': upper jaw with the lower handle (mirror image of half_a) ===== -->
  <!-- jaw 5 x 1.2 cm, gripping face on top -->
  <link name="half_b">
    <collision>
      <origin xyz="0.025 0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.012 0.009"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.025 0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.012 0.009"/></geometry>
      <material name="grip_blue"/>
    </visual>
  </link>
  <!-- tapered jaw nose -->
  <link name="half_b_nose">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.019 0.007 0.007"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.019 0.007 0.007"/></geometry>
      <material name="grip_blue"/>
    </visual>
  </link>
  <joint name="half_b_nose_fixed" type="fixed">
    <parent link="half_b"/>
    <child link="half_b_nose"/>
    <origin xyz="0.0545 0.0015 0" rpy="0 0 0"/>
  </joint>
  <!-- pivot boss -->
  <link name="half_b_boss">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.013" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.013" length="0.01"/></geometry>
      <material name="grip_blue"/>
    </visual>
  </link>
  <joint name="half_b_boss_fixed" type="fixed">
    <parent link="half_b"/>
    <child link="half_b_boss"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- steel handle neck -->
  <link name="half_b_neck">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.007" length="0.05277"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.007" length="0.05277"/></geometry>
      <material name="grip_blue"/>
    </visual>
  </link>
  <joint name="half_b_neck_fixed" type="fixed">
    <parent link="half_b"/>
    <child link="half_b_neck"/>
    <origin xyz="-0.034 -0.0075 0" rpy="0 0 -2.9702135"/>
  </joint>
  <!-- plastic-sleeved grip -->
  <link name="half_b_grip">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.05304"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.05304"/></geometry>
      <material name="grip_blue"/>
    </visual>
  </link>
  <joint name="half_b_grip_fixed" type="fixed">
    <parent link="half_b"/>
    <child link="half_b_grip"/>
    <origin xyz="-0.0865 -0.011 0" rpy="0 0 3.1038747"/>
  </joint>

  <!-- pivot rivet; jaws open 0.3 rad, closed at -0.3 -->
  <joint name="pivot" type="revolute">
    <parent link="half_a"/>
    <child link="half_b"/>
    <origin xyz="0 0 0.01" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.7" effort="10" velocity="3"/>
  </joint>
</robot>
