<?xml version="1.0"?>
<!-- A laptop: a base and a screen hinged along the base's back edge (x axis); at 0 the screen
     stands upright, positive values fold it back. -->
<robot name="laptop">
  <link name="base">
    <collision><origin xyz="0 0 0.009"/><geometry><box size="0.32 0.22 0.018"/></geometry></collision>
  </link>
  <link name="screen">
    <collision><origin xyz="0 -0.004 0.11"/><geometry><box size="0.32 0.008 0.21"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="screen"/>
    <origin xyz="0 0.11 0.018"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.4" upper="1.5" effort="1" velocity="1"/>
  </joint>
</robot>
