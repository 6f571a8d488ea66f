<?xml version="1.0"?>
<!-- a branched tree: fixed joints before the first active joint and inside the branches, rotated
     joint origins (rpy), axes that are not coordinate axes, a prismatic and a continuous joint,
     a held joint and a mimic joint, and inertia frames that are rotated and offset -->
<robot name="tree">
  <link name="base"/>
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="0.01 -0.02 0.15" rpy="0.1 -0.2 0.3"/>
      <mass value="5.0"/>
      <inertia ixx="0.08" ixy="0.005" ixz="-0.003" iyy="0.07" iyz="0.002" izz="0.04"/>
    </inertial>
  </link>
  <link name="chest">
    <inertial>
      <origin xyz="0.03 0.01 0.05" rpy="-0.4 0.2 0.7"/>
      <mass value="3.0"/>
      <inertia ixx="0.03" ixy="-0.002" ixz="0.001" iyy="0.025" iyz="0.003" izz="0.02"/>
    </inertial>
  </link>
  <link name="r_upper">
    <inertial>
      <origin xyz="0.0 -0.12 0.01" rpy="0.3 0.1 -0.5"/>
      <mass value="1.8"/>
      <inertia ixx="0.012" ixy="0.001" ixz="0.0005" iyy="0.003" iyz="-0.0008" izz="0.011"/>
    </inertial>
  </link>
  <link name="r_fore">
    <inertial>
      <origin xyz="0.11 0.005 -0.01" rpy="0.0 0.6 0.2"/>
      <mass value="1.2"/>
      <inertia ixx="0.002" ixy="0.0002" ixz="0.0001" iyy="0.009" iyz="0.0003" izz="0.0085"/>
    </inertial>
  </link>
  <link name="r_tool">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0.5 0.5 0.5"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <link name="r_ee"/>
  <link name="l_upper">
    <inertial>
      <origin xyz="0.01 0.1 -0.02" rpy="-0.2 0.4 0.1"/>
      <mass value="1.6"/>
      <inertia ixx="0.011" ixy="-0.001" ixz="0.0004" iyy="0.0035" iyz="0.0006" izz="0.010"/>
    </inertial>
  </link>
  <link name="l_slider">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0.2 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.003" ixy="0" ixz="0.0002" iyy="0.003" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="l_hand">
    <inertial>
      <origin xyz="0.04 0.01 0.0" rpy="0.1 0.2 0.3"/>
      <mass value="0.7"/>
      <inertia ixx="0.0009" ixy="0.0001" ixz="0" iyy="0.0012" iyz="0.0001" izz="0.0008"/>
    </inertial>
  </link>
  <link name="l_finger_a">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.00005"/>
    </inertial>
  </link>
  <link name="l_finger_b">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.00005"/>
    </inertial>
  </link>
  <link name="l_ee"/>
  <link name="head">
    <inertial>
      <origin xyz="0.02 0 0.08" rpy="0 0.3 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0003" iyy="0.005" iyz="0" izz="0.003"/>
    </inertial>
  </link>

  <joint name="pedestal_fixed" type="fixed">
    <parent link="base"/><child link="pedestal"/>
    <origin xyz="0.05 -0.02 0.3" rpy="0 0 0.2"/>
  </joint>
  <joint name="torso_yaw" type="revolute">
    <parent link="pedestal"/><child link="torso"/>
    <origin xyz="0 0 0.4" rpy="0.05 -0.03 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="1.5"/>
  </joint>
  <joint name="chest_fixed" type="fixed">
    <parent link="torso"/><child link="chest"/>
    <origin xyz="0.02 0 0.3" rpy="0.1 0.2 -0.1"/>
  </joint>
  <joint name="head_tilt" type="revolute">
    <parent link="chest"/><child link="head"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.8" effort="5" velocity="2.0"/>
  </joint>
  <joint name="r_shoulder" type="revolute">
    <parent link="chest"/><child link="r_upper"/>
    <origin xyz="0 -0.2 0.1" rpy="1.2 -0.3 0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="2.0"/>
  </joint>
  <joint name="r_elbow" type="continuous">
    <parent link="r_upper"/><child link="r_fore"/>
    <origin xyz="0.0 -0.25 0.0" rpy="-0.2 0.1 0.9"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.0"/>
  </joint>
  <joint name="r_tool_fixed" type="fixed">
    <parent link="r_fore"/><child link="r_tool"/>
    <origin xyz="0.22 0.01 0" rpy="0.3 -0.4 0.2"/>
  </joint>
  <joint name="r_ee_fixed" type="fixed">
    <parent link="r_tool"/><child link="r_ee"/>
    <origin xyz="0.05 0 0.01" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="l_shoulder" type="revolute">
    <parent link="chest"/><child link="l_upper"/>
    <origin xyz="0 0.2 0.1" rpy="-1.0 0.2 -0.3"/>
    <axis xyz="0.3 0.5 0.8"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="2.0"/>
  </joint>
  <joint name="l_slide" type="prismatic">
    <parent link="l_upper"/><child link="l_slider"/>
    <origin xyz="0.02 0.2 0.0" rpy="0.4 0 0.1"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-0.1" upper="0.15" effort="200" velocity="0.5"/>
  </joint>
  <joint name="l_wrist" type="revolute">
    <parent link="l_slider"/><child link="l_hand"/>
    <origin xyz="0 0 0.1" rpy="0.2 0.3 -0.6"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.0" upper="1.0" effort="10" velocity="4.0"/>
  </joint>
  <joint name="l_finger_a_joint" type="revolute">
    <parent link="l_hand"/><child link="l_finger_a"/>
    <origin xyz="0.08 0.02 0" rpy="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8" effort="2" velocity="2.0"/>
  </joint>
  <joint name="l_finger_b_joint" type="revolute">
    <parent link="l_hand"/><child link="l_finger_b"/>
    <origin xyz="0.08 -0.02 0" rpy="0 0 -0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0" effort="2" velocity="2.0"/>
    <mimic joint="l_finger_a_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="l_ee_fixed" type="fixed">
    <parent link="l_hand"/><child link="l_ee"/>
    <origin xyz="0.1 0 0" rpy="0.3 0 0"/>
  </joint>
</robot>
