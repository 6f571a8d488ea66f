<mujoco model="no_user">
  <size />
  <worldbody>
    <body name="base_link">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1"/>
      <body name="torso">
        <joint name="torso_yaw" type="hinge" axis="0 0 1"/>
        <geom type="box" size="0.05 0.05 0.2"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="torso_yaw" joint="torso_yaw" gear="1" ctrllimited="true" ctrlrange="-100 100"/>
  </actuator>
</mujoco>
