<?xml version="1.0"?>
<robot name="bad_origin">
  <link name="base_link"/>
  <link name="torso"/>
  <joint name="torso_yaw" type="revolute">
    <parent link="base_link"/><child link="torso"/>
    <origin xyz="0 0 high" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
</robot>
