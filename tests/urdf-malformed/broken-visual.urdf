<?xml version="1.0"?>
<!-- parts the engine never reads, broken: a <visual> without <geometry>, a <collision> with two
     shapes and a bad number, a <material> without a name, a <transmission> without anything.
     They are skipped unread, as urdfdom skips them -->
<robot name="defect">
  <material/>
  <link name="base"/>
  <link name="link1">
    <visual><origin xyz="not numbers"/></visual>
    <collision><geometry><box size="1 1"/><sphere radius="x"/></geometry></collision>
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
  <transmission/>
</robot>
