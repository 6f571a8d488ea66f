<mujoco model="base_not_free">
  <worldbody>
    <body name="base_link">
      <geom type="box" size="0.1 0.1 0.1"/>
    </body>
  </worldbody>
</mujoco>
