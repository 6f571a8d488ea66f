<mujoco model="no_base_link">
  <worldbody>
    <body name="chassis">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1"/>
    </body>
  </worldbody>
</mujoco>
