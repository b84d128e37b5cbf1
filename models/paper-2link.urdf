<?xml version="1.0"?>
<!--
Two-link planar articulated object in the spirit of Example 1 (Fig. 6) of Alvarado, Suarez, Roa,
"Determining independent contact regions to immobilize 2D articulated objects".
Overall about 33 cm: link1 16 cm plus a round knob (root, its frame origin is the free end Q0),
link2 about 15 cm with a hooked tip. The paper gives no dimensions; the links are sized like flat
1 cm hardwood or plastic cut-outs.

The outlines are irregular curves (rounded ends, a bump, a concave scoop and a bite-shaped
notch) and live in paper-2link.outlines.yaml beside this file, which chaingrasp reads instead of
the boxes below. The boxes are coarse stand-ins for other URDF viewers only.
Motion plane x-y, every hinge about z; default pose bent 0.45 rad at the joint.
-->
<robot name="paper-2link">
  <material name="link_grey"><color rgba="0.55 0.6 0.65 1"/></material>

  <!-- ===== body 'link1': 16 cm bar with a round knob, a bump and a scoop (see the outline file) ===== -->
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

  <!-- hinge at the distal end of link1; default bend 0.45 rad (joint value 0) -->
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.16 0 0" rpy="0 0 0.45"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="3"/>
  </joint>

  <!-- ===== body 'link2': 15 cm bar with a knuckle, a notch and a hooked tip (see the outline file) ===== -->
  <link name="link2">
    <collision>
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.032 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.07 0 0" rpy="0 0 0"/>
      <geometry><box size="0.14 0.032 0.01"/></geometry>
      <material name="link_grey"/>
    </visual>
  </link>
</robot>
