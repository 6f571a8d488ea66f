<mujoco model="bad_attribute">
  <option timestep="fast"/>
  <worldbody/>
</mujoco>
