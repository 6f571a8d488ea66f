<?xml version="1.0"?>
<mujoco model="not_a_urdf">
  <worldbody/>
</mujoco>
