<?xml version="1.0"?>
<!-- A planar mobile base (x, y, yaw on the floor) carrying a 4-DOF arm (three revolute joints and
     a prismatic one), written for rbd's joint-block fixtures (tests/fixtures/gen_joint_fixtures.py) and the
     scenario scenarios/planar-base-arm.json.
     The planar joint's origin is lifted and turned about z; its axis is z (Pinocchio ignores it). -->
<robot name="planar_base_arm">
  <link name="world"/>
  <link name="base">
    <inertial>
      <origin xyz="0.05 -0.02 0.1" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.4" ixy="0.01" ixz="-0.02" iyy="0.5" iyz="0.015" izz="0.6"/>
    </inertial>
  </link>
  <joint name="base_planar" type="planar">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.3 -0.2 0.15" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="shoulder">
    <inertial>
      <origin xyz="0 0.01 0.08" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.025" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="arm_yaw" type="revolute">
    <parent link="base"/>
    <child link="shoulder"/>
    <origin xyz="0.1 0.05 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="50" velocity="2"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0.01" rpy="0.1 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="arm_pitch" type="revolute">
    <parent link="shoulder"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.12" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9" upper="1.9" effort="50" velocity="2"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0.01 0" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.002" ixy="0.0002" ixz="0" iyy="0.015" iyz="0" izz="0.015"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <link name="slider">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="extend" type="prismatic">
    <parent link="forearm"/>
    <child link="slider"/>
    <origin xyz="0.3 0 0" rpy="0 0.2 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.15" effort="40" velocity="0.5"/>
  </joint>
  <link name="tool"/>
  <joint name="tool_fixed" type="fixed">
    <parent link="slider"/>
    <child link="tool"/>
    <origin xyz="0.08 0.01 -0.02" rpy="0.3 -0.2 0.1"/>
  </joint>
</robot>
