<?xml version="1.0"?>
<!-- A door with a handle: the leaf turns about the vertical post (z), the lever handle about the
     leaf's normal (y), so the two moving axes are not parallel. -->
<robot name="door_handle">
  <link name="frame">
    <collision><origin xyz="0 0 1.0"/><geometry><box size="0.06 0.06 2.0"/></geometry></collision>
  </link>
  <link name="leaf">
    <collision><origin xyz="0.43 0 1.0"/><geometry><box size="0.80 0.04 1.96"/></geometry></collision>
  </link>
  <link name="handle">
    <collision><origin xyz="0 -0.03 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision>
    <collision><origin xyz="-0.06 -0.055 0"/><geometry><box size="0.14 0.02 0.02"/></geometry></collision>
  </link>
  <joint name="leaf_hinge" type="revolute">
    <parent link="frame"/><child link="leaf"/>
    <origin xyz="0.03 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.6" effort="1" velocity="1"/>
  </joint>
  <joint name="handle_turn" type="revolute">
    <parent link="leaf"/><child link="handle"/>
    <origin xyz="0.75 -0.02 1.0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0" effort="1" velocity="1"/>
  </joint>
</robot>
