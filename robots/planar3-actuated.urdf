<?xml version="1.0"?>
<!-- The three-link planar arm of Chung, Chung & Youm, "Dynamic control of redundant manipulators
     based on stability condition": three joints about z, unit links along x, each a uniform thin
     rod of 10 kg (COM at 0.5 m, I = m l^2 / 12 = 10/12 kg m^2 about y and z, 0 about its own axis).
     The arm lies in the xy plane, so the default gravity along -z gives no joint torque.
     Joints are `continuous`: the paper's arm has no joint limits, and its start angle of 180 deg
     sits exactly on a +-pi limit. The tool frame `tip` is the end of link 3. -->
<!-- robots/planar3.urdf with 100 N·m actuators (effort limit) and viscous + Coulomb joint friction
     (<dynamics>): the plant of scenarios/paper-plant.json. -->
<robot name="planar3">
  <link name="base_link"/>
  <joint name="joint1" type="continuous">
    <limit effort="100" velocity="100"/>
    <dynamics damping="1.0" friction="2.0"/>
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <limit effort="100" velocity="100"/>
    <dynamics damping="1.0" friction="2.0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <limit effort="100" velocity="100"/>
    <dynamics damping="1.0" friction="2.0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/>
    </inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="link3"/>
    <child link="tip"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
