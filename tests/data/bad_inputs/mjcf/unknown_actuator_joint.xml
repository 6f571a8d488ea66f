<mujoco model="unknown_actuator_joint">
  <worldbody>
    <body name="base_link">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="torso_yaw" joint="torso_yaw"/>
  </actuator>
</mujoco>
