<?xml version="1.0"?>
<!-- 3D pliers: two arms stacked along z, each a round handle and a flat jaw, on one pivot pin. -->
<robot name="pliers_3d">
  <link name="arm_a">
    <collision><origin xyz="-0.07 -0.012 0" rpy="0 1.5708 0.17"/><geometry><cylinder radius="0.008" length="0.12"/></geometry></collision>
    <collision><origin xyz="0.035 0.004 0"/><geometry><box size="0.07 0.012 0.008"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.012" length="0.008"/></geometry></collision>
  </link>
  <link name="arm_b">
    <collision><origin xyz="-0.07 0.012 0" rpy="0 1.5708 -0.17"/><geometry><cylinder radius="0.008" length="0.12"/></geometry></collision>
    <collision><origin xyz="0.035 -0.004 0"/><geometry><box size="0.07 0.012 0.008"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.012" length="0.008"/></geometry></collision>
  </link>
  <joint name="pivot" type="revolute">
    <parent link="arm_a"/><child link="arm_b"/>
    <origin xyz="0 0 0.009"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="1" velocity="1"/>
  </joint>
</robot>
