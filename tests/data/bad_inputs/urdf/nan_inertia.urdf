<?xml version="1.0"?>
<robot name="nan_inertia">
  <link name="base_link"/>
  <link name="torso">
    <inertial>
      <mass value="2"/>
      <inertia ixx="nan" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="torso_yaw" type="revolute">
    <parent link="base_link"/><child link="torso"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
  </joint>
</robot>
