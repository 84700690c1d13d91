<?xml version="1.0"?>
<!-- a processing instruction without a target, inside a joint (found by cargo fuzz: it loaded,
     and urdf-rs refuses it) -->
<robot name="defect">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="j1" type="continuous">
    <??x>
    <parent link="base"/>
    <child link="link1"/>
  </joint>
</robot>
