<?xml version="1.0"?>
<!-- A box with a hinged lid: the lid turns about the box's back top edge (x axis). -->
<robot name="box_lid">
  <link name="box">
    <collision><origin xyz="0 0 0.06"/><geometry><box size="0.30 0.20 0.12"/></geometry></collision>
  </link>
  <link name="lid">
    <!-- The lid's frame is on the hinge line; at 0 it lies closed on the box. -->
    <collision><origin xyz="0 0.10 0.006"/><geometry><box size="0.30 0.20 0.012"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="box"/><child link="lid"/>
    <origin xyz="0 -0.10 0.12"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.0" effort="1" velocity="1"/>
  </joint>
</robot>
