<?xml version="1.0"?>
<!-- A spatial snake of 30 revolute joints for the hyper-redundant scenarios: thirty 0.1 m,
     0.5 kg links (solid cylinders of radius 0.03 m along x: I = m r^2 / 2 = 0.000225 about x,
     m (3 r^2 + l^2) / 12 = 0.000529167 kg m^2 about y and z, COM at mid-link), joints cycling
     yaw (about z), pitch (about y) and roll (about the link, x), limits +-90 deg, 300 N m, 4 rad/s. 3 m long, 15 kg. The tool
     frame `head` is the end of link 30. Written for this project. -->
<robot name="snake30">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint8" type="revolute">
    <parent link="link7"/>
    <child link="link8"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link8">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint9" type="revolute">
    <parent link="link8"/>
    <child link="link9"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link9">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint10" type="revolute">
    <parent link="link9"/>
    <child link="link10"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link10">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint11" type="revolute">
    <parent link="link10"/>
    <child link="link11"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link11">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint12" type="revolute">
    <parent link="link11"/>
    <child link="link12"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link12">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint13" type="revolute">
    <parent link="link12"/>
    <child link="link13"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link13">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint14" type="revolute">
    <parent link="link13"/>
    <child link="link14"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link14">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint15" type="revolute">
    <parent link="link14"/>
    <child link="link15"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link15">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint16" type="revolute">
    <parent link="link15"/>
    <child link="link16"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link16">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint17" type="revolute">
    <parent link="link16"/>
    <child link="link17"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link17">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint18" type="revolute">
    <parent link="link17"/>
    <child link="link18"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link18">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint19" type="revolute">
    <parent link="link18"/>
    <child link="link19"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link19">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint20" type="revolute">
    <parent link="link19"/>
    <child link="link20"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link20">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint21" type="revolute">
    <parent link="link20"/>
    <child link="link21"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link21">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint22" type="revolute">
    <parent link="link21"/>
    <child link="link22"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link22">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint23" type="revolute">
    <parent link="link22"/>
    <child link="link23"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link23">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint24" type="revolute">
    <parent link="link23"/>
    <child link="link24"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link24">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint25" type="revolute">
    <parent link="link24"/>
    <child link="link25"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link25">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint26" type="revolute">
    <parent link="link25"/>
    <child link="link26"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link26">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint27" type="revolute">
    <parent link="link26"/>
    <child link="link27"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link27">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint28" type="revolute">
    <parent link="link27"/>
    <child link="link28"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link28">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint29" type="revolute">
    <parent link="link28"/>
    <child link="link29"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link29">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="joint30" type="revolute">
    <parent link="link29"/>
    <child link="link30"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" effort="300" velocity="4"/>
  </joint>
  <link name="link30">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000225" ixy="0" ixz="0" iyy="0.000529167" iyz="0" izz="0.000529167"/>
    </inertial>
  </link>
  <joint name="head_joint" type="fixed">
    <parent link="link30"/>
    <child link="head"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="head"/>
</robot>
