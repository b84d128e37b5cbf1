<?xml version="1.0"?>
<!--
Four-link planar articulated object in the spirit of Example 3 (Fig. 8) of Alvarado, Suarez, Roa,
"Determining independent contact regions to immobilize 2D articulated objects".
Overall about 52 cm: links of 13, 12, 11 and 14 cm; link1 is the root, its frame origin the free end Q0.
The paper gives no dimensions; sized like flat 1 cm cut-outs, each link an irregular outline merged
from 3-4 primitives via fixed joints. Motion plane x-y, hinges about z; default bends 0.45, -0.5, 0.4 rad.
-->
<robot name="paper-4link-a">
  <material name="link_grey"><color rgba="0.55 0.6 0.65 1"/></material>

  <!-- ===== body 'link1': 13 cm bar, knob and bump ===== -->
  <!-- main bar 13 x 4 cm -->
  <link name="link1">
    <collision>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.04 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.04 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- round knob at the free end -->
  <link name="link1_knob">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link1_knob_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_knob"/>
    <origin xyz="0.005 0 0" rpy="0 0 0"/>
  </joint>
  <!-- bump on the upper edge -->
  <link name="link1_bump">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.011" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.011" length="0.04"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link1_bump_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_bump"/>
    <origin xyz="0.07 0.02 0" rpy="0 0 0"/>
  </joint>

  <!-- hinge at the distal end of link1; default bend 0.45 rad (joint value 0) -->
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.13 0 0" rpy="0 0 0.45"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link2': 12 cm bar with a slanted fin ===== -->
  <!-- bar 12 x 2.8 cm -->
  <link name="link2">
    <collision>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.028 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.028 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- knuckle disc over the hinge -->
  <link name="link2_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_knuckle_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- slanted fin under the lower edge -->
  <link name="link2_fin">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.014 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.014 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_fin_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_fin"/>
    <origin xyz="0.07 -0.02 0" rpy="0 0 0.5"/>
  </joint>

  <!-- hinge at the distal end of link2; default bend -0.5 rad (joint value 0) -->
  <joint name="joint2" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.12 0 0" rpy="0 0 -0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link3': 11 cm dog-bone ===== -->
  <!-- bar 11 x 2.6 cm -->
  <link name="link3">
    <collision>
      <origin xyz="0.055 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.026 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.055 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.026 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- proximal knuckle -->
  <link name="link3_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.019" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.019" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link3_knuckle_fixed" type="fixed">
    <parent link="link3"/>
    <child link="link3_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- distal knuckle -->
  <link name="link3_boss">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.019" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.019" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link3_boss_fixed" type="fixed">
    <parent link="link3"/>
    <child link="link3_boss"/>
    <origin xyz="0.11 0 0" rpy="0 0 0"/>
  </joint>

  <!-- hinge at the distal end of link3; default bend 0.4 rad (joint value 0) -->
  <joint name="joint3" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.11 0 0" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link4': 12 cm bar with a ball tip and a heel ===== -->
  <!-- bar 12 x 3 cm -->
  <link name="link4">
    <collision>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.03 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.03 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- knuckle disc over the hinge -->
  <link name="link4_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.021" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.021" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link4_knuckle_fixed" type="fixed">
    <parent link="link4"/>
    <child link="link4_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- ball tip -->
  <link name="link4_ball">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link4_ball_fixed" type="fixed">
    <parent link="link4"/>
    <child link="link4_ball"/>
    <origin xyz="0.125 0.005 0" rpy="0 0 0"/>
  </joint>
  <!-- heel under the lower edge -->
  <link name="link4_heel">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.0402"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.0402"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link4_heel_fixed" type="fixed">
    <parent link="link4"/>
    <child link="link4_heel"/>
    <origin xyz="0.05 -0.018 0" rpy="0 0 -0.0996687"/>
  </joint>
</robot>
