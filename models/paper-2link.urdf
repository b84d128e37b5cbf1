<?xml version="1.0"?>
<!--
Two-link planar articulated object in the spirit of Example 1 (Fig. 6) of Alvarado, Suarez, Roa,
"Determining independent contact regions to immobilize 2D articulated objects".
Overall about 31 cm: link1 16 cm (root, its frame origin is the free end Q0), link2 about 15 cm.
The paper gives no dimensions; the links are sized like flat 1 cm hardwood or plastic cut-outs,
each an irregular outline merged from 3 primitives via fixed joints (bar + rounded end + bump).
Motion plane x-y, every hinge about z; default pose bent 0.45 rad at the joint.
-->
<robot name="paper-2link">
  <material name="link_grey"><color rgba="0.55 0.6 0.65 1"/></material>

  <!-- ===== body 'link1': 16 cm bar with a round knob and a bump ===== -->
  <!-- main bar 16 x 4 cm -->
  <link name="link1">
    <collision>
      <origin xyz="0.08 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.04 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.08 0 0" rpy="0 0 0"/>
      <geometry><box size="0.16 0.04 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <!-- round knob at the free end -->
  <link name="link1_knob">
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
  <joint name="link1_knob_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_knob"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/>
  </joint>
  <!-- rounded bump on the upper edge -->
  <link name="link1_bump">
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.012" length="0.05"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963 0"/>
      <geometry><capsule radius="0.012" length="0.05"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link1_bump_fixed" type="fixed">
    <parent link="link1"/>
    <child link="link1_bump"/>
    <origin xyz="0.085 0.022 0" rpy="0 0 0"/>
  </joint>

  <!-- hinge at the distal end of link1; default bend 0.45 rad (joint value 0) -->
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.16 0 0" rpy="0 0 0.45"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link2': 13 cm bar with a knuckle and a hooked tip ===== -->
  <!-- bar 13 x 3.2 cm -->
  <link name="link2">
    <collision>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.032 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.065 0 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.032 0.01"/></geometry>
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
  <!-- tip bent down into a hook -->
  <link name="link2_hook">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.022 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.022 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
  <joint name="link2_hook_fixed" type="fixed">
    <parent link="link2"/>
    <child link="link2_hook"/>
    <origin xyz="0.135 -0.012 0" rpy="0 0 -0.6"/>
  </joint>
</robot>
