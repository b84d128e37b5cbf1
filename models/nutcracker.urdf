<?xml version="1.0"?>
<!--
Hinged metal nutcracker seen flat, 15 cm long: two 1.1-1.2 cm thick arms on a hinge at one end,
bowed out near the hinge into a 2 cm nut cavity (when closed); proportions of a typical 15 cm (6 inch)
zinc-alloy lever nutcracker. Motion plane x-y, hinge about z at the origin.
Joint value 0 opens the arms 0.3 rad (joint origin yaw); -0.3 closes them.
-->
<robot name="nutcracker">
  <material name="zinc"><color rgba="0.7 0.7 0.72 1"/></material>

  <!-- ===== body 'arm_a': lower arm (root; frame at the hinge) ===== -->
  <!-- hinge knuckle -->
  <link name="arm_a">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.012"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.012"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <!-- cheek bowing out round the nut -->
  <link name="arm_a_cheek">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02907"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02907"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_a_cheek_fixed" type="fixed">
    <parent link="arm_a"/>
    <child link="arm_a_cheek"/>
    <origin xyz="0.017 -0.0095 0" rpy="0 0 -0.4636476"/>
  </joint>
  <!-- jaw closing in behind the nut -->
  <link name="arm_a_jaw">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02657"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02657"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_a_jaw_fixed" type="fixed">
    <parent link="arm_a"/>
    <child link="arm_a_jaw"/>
    <origin xyz="0.0425 -0.0115 0" rpy="0 0 0.3455556"/>
  </joint>
  <!-- handle -->
  <link name="arm_a_handle">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0055" length="0.08701"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0055" length="0.08701"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_a_handle_fixed" type="fixed">
    <parent link="arm_a"/>
    <child link="arm_a_handle"/>
    <origin xyz="0.0985 -0.0065 0" rpy="0 0 0.0114937"/>
  </joint>
  <!-- ball end of the handle -->
  <link name="arm_a_grip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0085"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0085"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_a_grip_fixed" type="fixed">
    <parent link="arm_a"/>
    <child link="arm_a_grip"/>
    <origin xyz="0.142 -0.006 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body 'arm_b': upper arm (mirror image of arm_a) ===== -->
  <!-- hinge knuckle -->
  <link name="arm_b">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.012"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.012"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <!-- cheek bowing out round the nut -->
  <link name="arm_b_cheek">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02907"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02907"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_b_cheek_fixed" type="fixed">
    <parent link="arm_b"/>
    <child link="arm_b_cheek"/>
    <origin xyz="0.017 0.0095 0" rpy="0 0 0.4636476"/>
  </joint>
  <!-- jaw closing in behind the nut -->
  <link name="arm_b_jaw">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02657"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.006" length="0.02657"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_b_jaw_fixed" type="fixed">
    <parent link="arm_b"/>
    <child link="arm_b_jaw"/>
    <origin xyz="0.0425 0.0115 0" rpy="0 0 -0.3455556"/>
  </joint>
  <!-- handle -->
  <link name="arm_b_handle">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0055" length="0.08701"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.0055" length="0.08701"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_b_handle_fixed" type="fixed">
    <parent link="arm_b"/>
    <child link="arm_b_handle"/>
    <origin xyz="0.0985 0.0065 0" rpy="0 0 -0.0114937"/>
  </joint>
  <!-- ball end of the handle -->
  <link name="arm_b_grip">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0085"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0085"/></geometry>
      <material name="zinc"/>
    </visual>
  </link>
  <joint name="arm_b_grip_fixed" type="fixed">
    <parent link="arm_b"/>
    <child link="arm_b_grip"/>
    <origin xyz="0.142 0.006 0" rpy="0 0 0"/>
  </joint>

  <!-- hinge; arms open 0.3 rad, closed at -0.3 -->
  <joint name="hinge" type="revolute">
    <parent link="arm_a"/>
    <child link="arm_b"/>
    <origin xyz="0 0 0.012" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.35" upper="0.8" effort="10" velocity="3"/>
  </joint>
</robot>
