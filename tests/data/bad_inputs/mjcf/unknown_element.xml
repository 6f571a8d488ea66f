<mujoco model="unknown_element">
  <worldbody>
    <robot name="base_link"/>
  </worldbody>
</mujoco>
