<?xml version="1.0"?>
<!-- A compass-gait walker in the style of the robotics toolboxes' examples (written for
     chaingrasp's tests): its planar freedom is spelled out as a floating base of two sliders and
     a hinge from `world` through links that carry only inertia, then two legs at the hip. -->
<robot name="compass_gait">
  <link name="world"/>
  <link name="base_x">
    <inertial><mass value="0"/></inertial>
  </link>
  <link name="base_xz">
    <inertial><mass value="0"/></inertial>
  </link>
  <link name="left_leg">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.02" length="1"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.5"/>
      <geometry><box size="0.04 0.04 1"/></geometry>
    </collision>
    <collision>
      <!-- a contact marker at the foot -->
      <origin xyz="0 0 -1"/>
      <geometry><sphere radius="0"/></geometry>
    </collision>
  </link>
  <link name="right_leg">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.5"/>
      <geometry><box size="0.04 0.04 1"/></geometry>
    </collision>
  </link>
  <joint name="floating_base_x" type="prismatic">
    <parent link="world"/>
    <child link="base_x"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="floating_base_z" type="prismatic">
    <parent link="base_x"/>
    <child link="base_xz"/>
    <origin xyz="0 0 1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="floating_base_pitch" type="continuous">
    <parent link="base_xz"/>
    <child link="left_leg"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0"/>
  </joint>
  <joint name="hip" type="continuous">
    <parent link="left_leg"/>
    <child link="right_leg"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0"/>
  </joint>
  <transmission type="SimpleTransmission" name="hip_trans">
    <actuator name="hip_torque"/>
    <joint name="hip"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
