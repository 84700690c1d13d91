<?xml version="1.0"?>
<!-- joint j1 type='floating' below a moving joint: loads, a 6-DOF joint block inside the tree (as in Pinocchio) -->
<robot name="defect">
  <link name="base"/>
  <link name="link0">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j0" type="continuous">
    <parent link="base"/>
    <child link="link0"/>
  </joint>
  <joint name="j1" type="floating">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
</robot>
