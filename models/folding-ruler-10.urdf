<?xml version="1.0"?>
<!--
Carpenter's folding rule (Zollstock), the whole 2 m: 10 slats, each 20 cm x 1.6 cm x 3 mm, hinged end to end
(a common 2 m wooden folding rule, slats 200 mm long, 16 mm wide). Motion plane x-y, hinges about z at the
slat ends. Default pose partly folded in a zig-zag like folding-ruler.urdf: the joint origins alternate yaw
+2.0 / -2.0 rad, so neighbouring slats meet at about 65 degrees.
Joint value -2.0 (odd joints) / +2.0 (even joints) straightens a hinge, about +1.1 / -1.1 folds it shut.
-->
<robot name="folding-ruler-10">
  <material name="wood_yellow"><color rgba="0.95 0.8 0.2 1"/></material>

  <!-- ===== body 'slat1': slat 1 (root; frame at its free end) ===== -->
  <link name="slat1">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 1 and 2, folded 2 rad -->
  <joint name="hinge1" type="revolute">
    <parent link="slat1"/>
    <child link="slat2"/>
    <origin xyz="0.2 0 0.003" rpy="0 0 2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="1.25" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat2': slat 2 ===== -->
  <link name="slat2">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 2 and 3, folded -2 rad -->
  <joint name="hinge2" type="revolute">
    <parent link="slat2"/>
    <child link="slat3"/>
    <origin xyz="0.2 0 0.006" rpy="0 0 -2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.25" upper="2.2" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat3': slat 3 ===== -->
  <link name="slat3">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 3 and 4, folded 2 rad -->
  <joint name="hinge3" type="revolute">
    <parent link="slat3"/>
    <child link="slat4"/>
    <origin xyz="0.2 0 0.009" rpy="0 0 2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="1.25" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat4': slat 4 ===== -->
  <link name="slat4">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 4 and 5, folded -2 rad -->
  <joint name="hinge4" type="revolute">
    <parent link="slat4"/>
    <child link="slat5"/>
    <origin xyz="0.2 0 0.012" rpy="0 0 -2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.25" upper="2.2" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat5': slat 5 ===== -->
  <link name="slat5">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 5 and 6, folded 2 rad -->
  <joint name="hinge5" type="revolute">
    <parent link="slat5"/>
    <child link="slat6"/>
    <origin xyz="0.2 0 0.015" rpy="0 0 2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="1.25" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat6': slat 6 ===== -->
  <link name="slat6">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 6 and 7, folded -2 rad -->
  <joint name="hinge6" type="revolute">
    <parent link="slat6"/>
    <child link="slat7"/>
    <origin xyz="0.2 0 0.018" rpy="0 0 -2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.25" upper="2.2" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat7': slat 7 ===== -->
  <link name="slat7">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 7 and 8, folded 2 rad -->
  <joint name="hinge7" type="revolute">
    <parent link="slat7"/>
    <child link="slat8"/>
    <origin xyz="0.2 0 0.021" rpy="0 0 2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="1.25" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat8': slat 8 ===== -->
  <link name="slat8">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 8 and 9, folded -2 rad -->
  <joint name="hinge8" type="revolute">
    <parent link="slat8"/>
    <child link="slat9"/>
    <origin xyz="0.2 0 0.024" rpy="0 0 -2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.25" upper="2.2" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat9': slat 9 ===== -->
  <link name="slat9">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>

  <!-- hinge between slat 9 and 10, folded 2 rad -->
  <joint name="hinge9" type="revolute">
    <parent link="slat9"/>
    <child link="slat10"/>
    <origin xyz="0.2 0 0.027" rpy="0 0 2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="1.25" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'slat10': slat 10 ===== -->
  <link name="slat10">
    <collision>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.016 0.003"/></geometry>
      <material name="wood_yellow"/>
    </visual>
  </link>
</robot>
