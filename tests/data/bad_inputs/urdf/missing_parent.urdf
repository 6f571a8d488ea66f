<?xml version="1.0"?>
<robot name="missing_parent">
  <link name="base_link"/>
  <link name="torso"/>
  <joint name="torso_yaw" type="revolute">
    <parent link="chassis"/><child link="torso"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
</robot>
