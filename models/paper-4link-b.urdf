<?xml version="1.0"?>
<!--
Four-link planar articulated object in the spirit of Example 4 (Fig. 9) of Alvarado, Suarez, Roa,
"Determining independent contact regions to immobilize 2D articulated objects", where the third
link carries no contact: here link3 is a short slim connector (8 cm x 1.4 cm) between bulky links.
Overall about 49 cm: links of 14, 13, 8 and 15 cm; link1 is the root, its frame origin the free end Q0.
The paper gives no dimensions; sized like flat 1 cm cut-outs, each link an irregular outline merged
from 2-4 primitives via fixed joints. Motion plane x-y, hinges about z; default bends 0.5, 0.35, -0.55 rad.
-->
<robot name="paper-4link-b">
  <material name="link_grey"><color rgba="0.55 0.6 0.65 1"/></material>

  <!-- ===== body 'link1': 14 cm bar, knob and belly ===== -->
  <!-- main bar 14 x 4.2 cm -->
  <link name="link1">
    <collision>
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.042 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.042 0.01"/></geometry>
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
    <origin xyz="0.008 0 0" rpy="0 0 0"/>
  </joint>
  <!-- bulge under the lower edge -->
  <link name="link1_belly">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.012" length="0.05009"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.012" length="0.05009"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link1_belly_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_belly"/>
    <origin xyz="0.075 -0.0215 0" rpy="0 0 0.0599282"/>
  </joint>

  <!-- hinge at the distal end of link1; default bend 0.5 rad (joint value 0) -->
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.14 0 0" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link2': 13 cm bar with a slanted crest ===== -->
  <!-- bar 13 x 3.4 cm -->
  <link name="link2">
    <collision>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.034 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.034 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- knuckle disc over the hinge -->
  <link name="link2_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.024" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.024" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_knuckle_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- slanted crest on the upper edge -->
  <link name="link2_crest">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.016 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_crest_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_crest"/>
    <origin xyz="0.075 0.02 0" rpy="0 0 -0.35"/>
  </joint>

  <!-- hinge at the distal end of link2; default bend 0.35 rad (joint value 0) -->
  <joint name="joint2" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.13 0 0" rpy="0 0 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link3': short slim connector (the link meant to carry no contact) ===== -->
  <!-- slim bar 8 x 1.4 cm -->
  <link name="link3">
    <collision>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.014 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.014 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- proximal eye -->
  <link name="link3_eye">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link3_eye_fixed" type="fixed">
    <parent link="link3"/>
    <child link="link3_eye"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- distal eye -->
  <link name="link3_eye2">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link3_eye2_fixed" type="fixed">
    <parent link="link3"/>
    <child link="link3_eye2"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
  </joint>

  <!-- hinge at the distal end of link3; default bend -0.55 rad (joint value 0) -->
  <joint name="joint3" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.08 0 0" rpy="0 0 -0.55"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link4': 13 cm bar with a round paddle and a spur ===== -->
  <!-- bar 13 x 3.6 cm -->
  <link name="link4">
    <collision>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.036 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.036 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- knuckle disc over the hinge -->
  <link name="link4_knuckle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.024" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.024" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link4_knuckle_fixed" type="fixed">
    <parent link="link4"/>
    <child link="link4_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- round paddle at the tip -->
  <link name="link4_paddle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link4_paddle_fixed" type="fixed">
    <parent link="link4"/>
    <child link="link4_paddle"/>
    <origin xyz="0.135 0 0" rpy="0 0 0"/>
  </joint>
  <!-- spur on the upper edge -->
  <link name="link4_spur">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.037"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.009" length="0.037"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link4_spur_fixed" type="fixed">
    <parent link="link4"/>
    <child link="link4_spur"/>
    <origin xyz="0.0675 0.024 0" rpy="0 0 0.3302974"/>
  </joint>
</robot>
