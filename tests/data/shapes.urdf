<?xml version="1.0"?>
<!-- Test model for outline files: shapes.outlines.yaml beside it replaces the base's box and
     gives the arm, which has no URDF geometry, its outline. -->
<robot name="shapes">
  <link name="base">
    <collision>
      <origin xyz="0.06 0 0"/>
      <geometry><box size="0.12 0.04 0.01"/></geometry>
    </collision>
  </link>
  <link name="arm"/>
  <joint name="elbow" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0.12 0 0" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5"/>
  </joint>
</robot>
