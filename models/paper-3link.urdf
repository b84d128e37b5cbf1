<?xml version="1.0"?>
<!--
Three-link planar articulated object in the spirit of Example 2 (Fig. 7) of Alvarado, Suarez, Roa,
"Determining independent contact regions to immobilize 2D articulated objects".
Overall about 43 cm: links of 15, 12 and 16 cm; link1 is the root, its frame origin the free end Q0.
The paper gives no dimensions; sized like flat 1 cm cut-outs, each link an irregular outline merged
from 3-4 primitives via fixed joints. Motion plane x-y, hinges about z; default bends 0.5 and -0.45 rad.
-->
<robot name="paper-3link">
  <material name="link_grey"><color rgba="0.55 0.6 0.65 1"/></material>

  <!-- ===== body 'link1': 15 cm bar, round end, belly bulge ===== -->
  <!-- main bar 15 x 3.6 cm -->
  <link name="link1">
    <collision>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.036 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <geometry><box size="0.15 0.036 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- round free end -->
  <link name="link1_end">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.026" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.026" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link1_end_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_end"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- bulge under the lower edge -->
  <link name="link1_belly">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.01" length="0.05016"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.01" length="0.05016"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link1_belly_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_belly"/>
    <origin xyz="0.075 -0.02 0" rpy="0 0 -0.07983"/>
  </joint>

  <!-- hinge at the distal end of link1; default bend 0.5 rad (joint value 0) -->
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.15 0 0" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link2': 12 cm dog-bone with a ridge ===== -->
  <!-- bar 12 x 2.4 cm -->
  <link name="link2">
    <collision>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.024 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.024 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- proximal knuckle -->
  <link name="link2_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_knuckle_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- distal knuckle -->
  <link name="link2_boss">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_boss_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_boss"/>
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
  </joint>
  <!-- ridge on the upper edge -->
  <link name="link2_ridge">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.008" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.008" length="0.04"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_ridge_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_ridge"/>
    <origin xyz="0.06 0.012 0" rpy="0 0 0"/>
  </joint>

  <!-- hinge at the distal end of link2; default bend -0.45 rad (joint value 0) -->
  <joint name="joint2" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.12 0 0" rpy="0 0 -0.45"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link3': 14 cm bar ending in an upturned horn ===== -->
  <!-- bar 14 x 3 cm -->
  <link name="link3">
    <collision>
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.03 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.03 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- knuckle disc over the hinge -->
  <link name="link3_knuckle">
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
  <joint name="link3_knuckle_fixed" type="fixed">
    <parent link="link3"/>
    <child link="link3_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- tip horn angled upwards -->
  <link name="link3_horn">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.012" length="0.05831"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.012" length="0.05831"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link3_horn_fixed" type="fixed">
    <parent link="link3"/>
    <child link="link3_horn"/>
    <origin xyz="0.145 0.015 0" rpy="0 0 0.5404195"/>
  </joint>
</robot>
