<?xml version="1.0"?>
<!-- A drawer: a cabinet of five walls and a drawer that slides out along x, with a knob fixed
     to its front. -->
<robot name="drawer">
  <link name="cabinet">
    <collision><origin xyz="0 0 0.01"/><geometry><box size="0.40 0.40 0.02"/></geometry></collision>
    <collision><origin xyz="0 0 0.29"/><geometry><box size="0.40 0.40 0.02"/></geometry></collision>
    <collision><origin xyz="0 -0.19 0.15"/><geometry><box size="0.40 0.02 0.26"/></geometry></collision>
    <collision><origin xyz="0 0.19 0.15"/><geometry><box size="0.40 0.02 0.26"/></geometry></collision>
    <collision><origin xyz="-0.19 0 0.15"/><geometry><box size="0.02 0.36 0.26"/></geometry></collision>
  </link>
  <link name="drawer">
    <collision><origin xyz="0 0 0"/><geometry><box size="0.36 0.34 0.24"/></geometry></collision>
  </link>
  <link name="knob">
    <collision><origin xyz="0.02 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.015" length="0.04"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="cabinet"/><child link="drawer"/>
    <origin xyz="0.02 0 0.15"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="1" velocity="1"/>
  </joint>
  <joint name="knob_mount" type="fixed">
    <parent link="drawer"/><child link="knob"/>
    <origin xyz="0.18 0 0"/>
  </joint>
</robot>
