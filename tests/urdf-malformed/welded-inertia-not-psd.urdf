<?xml version="1.0"?>
<!-- antenna, a 1 mg link welded to the fixed base, has an indefinite inertia (izz = -1e-10):
     it cannot change any quantity of a fixed-base robot, so it loads with a warning -->
<robot name="defect">
  <link name="base"/>
  <link name="antenna">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="-1e-10"/>
    </inertial>
  </link>
  <joint name="antenna_joint" type="fixed">
    <parent link="base"/>
    <child link="antenna"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
