<?xml version="1.0"?>
<!-- an empty <texture/> in a visual material, as in the iCub and Romeo descriptions: urdfdom
     takes the filename as optional, and the engine never reads materials -->
<robot name="defect">
  <link name="base"/>
  <link name="link1">
    <visual>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
      <material name="skin"><color rgba="1 1 1 1"/><texture/></material>
    </visual>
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
