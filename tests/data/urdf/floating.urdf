<?xml version="1.0"?>
<!-- a floating joint: fine when held, an error when asked to be active -->
<robot name="floating">
  <link name="world"/>
  <link name="body">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="free" type="floating">
    <parent link="world"/><child link="body"/>
  </joint>
  <joint name="hinge" type="revolute">
    <parent link="body"/><child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
