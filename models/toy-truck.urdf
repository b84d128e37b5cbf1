<?xml version="1.0"?>
<!--
Toy dump truck seen from the side, about 25 cm long without the plough (30 cm with it) and 11 cm high (chunky plastic sand-pit toy
proportions, e.g. a 25 cm toy tipper: 6 cm wheels, cab 6 x 6.5 cm, tipping bed 17.7 x 5 cm).
Motion plane x-y (x forward, y up). A branched tree rooted at the chassis:
  chassis -> dump bed (hinged at the rear top, tipped 0.35 rad at joint value 0) -> tailgate
             (hinged at the top of the bed's rear wall, swung 0.35 rad back so it hangs plumb);
  chassis -> front plough (hinged at the front bumper, lowered 0.1 rad).
4 bodies, 3 revolute joints; the root has two children.
-->
<robot name="toy-truck">
  <material name="chassis_red"><color rgba="0.85 0.15 0.1 1"/></material>
  <material name="bed_yellow"><color rgba="0.95 0.75 0.1 1"/></material>
  <material name="plough_grey"><color rgba="0.4 0.4 0.45 1"/></material>

  <!-- ===== body 'chassis': chassis (root; frame at the rear end on the ground) ===== -->
  <!-- chassis frame 25 x 2 cm -->
  <link name="chassis">
    <collision>
      <origin xyz="0.125 0.04 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.02 0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.125 0.04 0" rpy="0 0 0"/>
      <geometry><box size="0.25 0.02 0.08"/></geometry>
      <material name="chassis_red"/>
    </visual>
  </link>
  <!-- cab 6 x 6.5 cm -->
  <link name="chassis_cab">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.065 0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.065 0.08"/></geometry>
      <material name="chassis_red"/>
    </visual>
  </link>
  <joint name="chassis_cab_fixed" type="fixed">
    <parent link="chassis"/>
    <child link="chassis_cab"/>
    <origin xyz="0.215 0.0775 0" rpy="0 0 0"/>
  </joint>
  <!-- rear wheel, 6 cm -->
  <link name="chassis_rear_wheel">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
      <material name="chassis_red"/>
    </visual>
  </link>
  <joint name="chassis_rear_wheel_fixed" type="fixed">
    <parent link="chassis"/>
    <child link="chassis_rear_wheel"/>
    <origin xyz="0.055 0.03 0" rpy="0 0 0"/>
  </joint>
  <!-- front wheel, 6 cm -->
  <link name="chassis_front_wheel">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
      <material name="chassis_red"/>
    </visual>
  </link>
  <joint name="chassis_front_wheel_fixed" type="fixed">
    <parent link="chassis"/>
    <child link="chassis_front_wheel"/>
    <origin xyz="0.205 0.03 0" rpy="0 0 0"/>
  </joint>
  <!-- tipping hinge bracket at the rear top -->
  <link name="chassis_bracket">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.024 0.013 0.06"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.024 0.013 0.06"/></geometry>
      <material name="chassis_red"/>
    </visual>
  </link>
  <joint name="chassis_bracket_fixed" type="fixed">
    <parent link="chassis"/>
    <child link="chassis_bracket"/>
    <origin xyz="0.012 0.0515 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body 'bed': tipping dump bed, hinged at the rear top of the chassis ===== -->
  <!-- dump bed 17.7 x 5 cm -->
  <link name="bed">
    <collision>
      <origin xyz="0.0765 0.025 0" rpy="0 0 0"/>
      <geometry><box size="0.177 0.05 0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0765 0.025 0" rpy="0 0 0"/>
      <geometry><box size="0.177 0.05 0.09"/></geometry>
      <material name="bed_yellow"/>
    </visual>
  </link>
  <!-- cab protector reaching over the cab -->
  <link name="bed_canopy">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.062 0.01 0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.062 0.01 0.09"/></geometry>
      <material name="bed_yellow"/>
    </visual>
  </link>
  <joint name="bed_canopy_fixed" type="fixed">
    <parent link="bed"/>
    <child link="bed_canopy"/>
    <origin xyz="0.181 0.047 0" rpy="0 0 0"/>
  </joint>
  <!-- hinge ear -->
  <link name="bed_ear">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.008" length="0.09"/></geometry>
      <material name="bed_yellow"/>
    </visual>
  </link>
  <joint name="bed_ear_fixed" type="fixed">
    <parent link="bed"/>
    <child link="bed_ear"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body 'tailgate': tailgate hinged at the top of the bed's rear wall ===== -->
  <!-- tailgate 6.2 x 1.4 cm -->
  <link name="tailgate">
    <collision>
      <origin xyz="-0.007 -0.031 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.062 0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.007 -0.031 0" rpy="0 0 0"/>
      <geometry><box size="0.014 0.062 0.09"/></geometry>
      <material name="bed_yellow"/>
    </visual>
  </link>
  <!-- hinge knuckle -->
  <link name="tailgate_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.007" length="0.09"/></geometry>
      <material name="bed_yellow"/>
    </visual>
  </link>
  <joint name="tailgate_knuckle_fixed" type="fixed">
    <parent link="tailgate"/>
    <child link="tailgate_knuckle"/>
    <origin xyz="-0.004 0 0" rpy="0 0 0"/>
  </joint>
  <!-- spill lip at the bottom -->
  <link name="tailgate_lip">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.005" length="0.02025"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.005" length="0.02025"/></geometry>
      <material name="bed_yellow"/>
    </visual>
  </link>
  <joint name="tailgate_lip_fixed" type="fixed">
    <parent link="tailgate"/>
    <child link="tailgate_lip"/>
    <origin xyz="-0.0165 -0.0655 0" rpy="0 0 -2.7886023"/>
  </joint>

  <!-- ===== body 'plough': front plough on a hinged push frame ===== -->
  <!-- push frame 3.2 x 1.6 cm -->
  <link name="plough">
    <collision>
      <origin xyz="0.016 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.016 0.06"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.016 0 0" rpy="0 0 0"/>
      <geometry><box size="0.032 0.016 0.06"/></geometry>
      <material name="plough_grey"/>
    </visual>
  </link>
  <!-- mouldboard 7.8 cm tall -->
  <link name="plough_blade">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.012 0.078 0.12"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.012 0.078 0.12"/></geometry>
      <material name="plough_grey"/>
    </visual>
  </link>
  <joint name="plough_blade_fixed" type="fixed">
    <parent link="plough"/>
    <child link="plough_blade"/>
    <origin xyz="0.034 0.003 0" rpy="0 0 0"/>
  </joint>
  <!-- curled top of the mouldboard -->
  <link name="plough_top_lip">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.005" length="0.01118"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.005" length="0.01118"/></geometry>
      <material name="plough_grey"/>
    </visual>
  </link>
  <joint name="plough_top_lip_fixed" type="fixed">
    <parent link="plough"/>
    <child link="plough_top_lip"/>
    <origin xyz="0.041 0.0445 0" rpy="0 0 0.4636476"/>
  </joint>
  <!-- cutting edge -->
  <link name="plough_edge">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.005" length="0.01118"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.005" length="0.01118"/></geometry>
      <material name="plough_grey"/>
    </visual>
  </link>
  <joint name="plough_edge_fixed" type="fixed">
    <parent link="plough"/>
    <child link="plough_edge"/>
    <origin xyz="0.0415 -0.037 0" rpy="0 0 -0.1798535"/>
  </joint>

  <!-- tipping hinge at the rear top; bed tipped 0.35 rad, -0.35 lowers it onto the chassis -->
  <joint name="bed_tip" type="revolute">
    <parent link="chassis"/>
    <child link="bed"/>
    <origin xyz="0.012 0.058 0" rpy="0 0 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.4" upper="0.8" effort="10" velocity="3"/>
  </joint>

  <!-- tailgate hinge at the top of the rear wall; +0.35 closes it against the bed -->
  <joint name="tailgate_hinge" type="revolute">
    <parent link="bed"/>
    <child link="tailgate"/>
    <origin xyz="-0.012 0.05 0" rpy="0 0 -0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="0.45" effort="10" velocity="3"/>
  </joint>

  <!-- plough hinge at the front bumper; lowered 0.1 rad -->
  <joint name="plough_hinge" type="revolute">
    <parent link="chassis"/>
    <child link="plough"/>
    <origin xyz="0.25 0.045 0" rpy="0 0 -0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.8" effort="10" velocity="3"/>
  </joint>
</robot>
