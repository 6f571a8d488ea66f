<?xml version="1.0"?>
<!-- malformed XML: the second link is never closed -->
<robot name="malformed">
  <link name="base"/>
  <link name="link1">
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
