<?xml version="1.0"?>
<robot name="active_joint_fixed">
  <link name="base_link"/>
  <link name="torso"/>
  <joint name="torso_yaw" type="fixed">
    <parent link="base_link"/><child link="torso"/>
  </joint>
</robot>
