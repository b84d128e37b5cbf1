<?xml version="1.0"?>
<!--
Lazy tongs (a pantograph of three scissor cells) seen flat, about 57 cm long extended: six 20 cm
bars crossing at 60 degrees, finger rings on the first two and short jaws on the last two. The
tree joins the first cell's crossing and every cell's ends; the second and third crossings are
Drake <loop_joint>s (one with attributes, one with a nested <origin>), closing two loops: six
bodies, five tree joints, two loop joints, one degree of freedom. Motion plane x-y.
-->
<robot name="pantograph">
  <material name="steel"><color rgba="0.5 0.52 0.55 1"/></material>
  <material name="grip"><color rgba="0.8 0.2 0.1 1"/></material>

  <link name="a1">
    <collision>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
      <material name="grip"/>
    </visual>
    <collision>
      <origin xyz="-0.08660 -0.05000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.08660 -0.05000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.008"/></geometry>
      <material name="grip"/>
    </visual>
  </link>
  <link name="b1">
    <collision>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 -0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00000 0.00000 0" rpy="0 0 -0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
      <material name="grip"/>
    </visual>
    <collision>
      <origin xyz="-0.08660 0.05000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.08660 0.05000 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.008"/></geometry>
      <material name="grip"/>
    </visual>
  </link>
  <link name="b2">
    <collision>
      <origin xyz="0.08660 -0.05000 0" rpy="0 0 -0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08660 -0.05000 0" rpy="0 0 -0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="a2">
    <collision>
      <origin xyz="0.08660 0.05000 0" rpy="0 0 0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08660 0.05000 0" rpy="0 0 0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="b3">
    <collision>
      <origin xyz="0.08660 -0.05000 0" rpy="0 0 -0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08660 -0.05000 0" rpy="0 0 -0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.18821 -0.10000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.04200 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.18821 -0.10000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.04200 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="a3">
    <collision>
      <origin xyz="0.08660 0.05000 0" rpy="0 0 0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08660 0.05000 0" rpy="0 0 0.523599"/>
      <geometry><box size="0.21400 0.01400 0.008"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.18821 0.10000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.04200 0.01200 0.008"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.18821 0.10000 0" rpy="0 0 0.000000"/>
      <geometry><box size="0.04200 0.01200 0.008"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="cross1" type="revolute">
    <parent link="a1"/>
    <child link="b1"/>
    <origin xyz="0.00000 0.00000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="1"/>
  </joint>
  <joint name="a1_b2" type="revolute">
    <parent link="a1"/>
    <child link="b2"/>
    <origin xyz="0.08660 0.05000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="1"/>
  </joint>
  <joint name="b1_a2" type="revolute">
    <parent link="b1"/>
    <child link="a2"/>
    <origin xyz="0.08660 -0.05000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="1"/>
  </joint>
  <joint name="b2_a3" type="revolute">
    <parent link="b2"/>
    <child link="a3"/>
    <origin xyz="0.17321 -0.10000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="1"/>
  </joint>
  <joint name="a2_b3" type="revolute">
    <parent link="a2"/>
    <child link="b3"/>
    <origin xyz="0.17321 0.10000 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="1"/>
  </joint>
  <loop_joint name="cross2" type="continuous">
    <axis xyz="0 0 1"/>
    <link1 link="a2" xyz="0.08660 0.05000 0" rpy="0 0 0"/>
    <link2 link="b2" xyz="0.08660 -0.05000 0" rpy="0 0 0"/>
  </loop_joint>
  <loop_joint name="cross3" type="continuous">
    <axis xyz="0 0 1"/>
    <link1 link="a3" xyz="0.08660 0.05000 0" rpy="0 0 0"/>
    <link2 link="b3">
      <origin xyz="0.08660 -0.05000 0" rpy="0 0 0"/>
    </link2>
  </loop_joint>
</robot>
