<?xml version="1.0"?>
<!-- link1 is a point mass whose exporter wrote ixz = 2.4e-35: principal moments ±2.4e-35, far
     below the tolerance of a 1 kg link 0.5 m across (1e-9 · 1 kg · (0.5 m)²) -->
<robot name="defect">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="2.40741e-35" iyy="0" iyz="0" izz="0"/>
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
