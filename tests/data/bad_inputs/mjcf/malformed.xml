<mujoco model="broken">
  <worldbody>
    <body name="base_link">
  </worldbody>
</mujoco>
