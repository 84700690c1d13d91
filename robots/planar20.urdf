<?xml version="1.0"?>
<!-- The paper's planar arm scaled to 20 links (Chung, Chung & Youm's three 1 m, 10 kg rods
     become twenty 0.15 m, 1.5 kg uniform thin rods: the same 3 m reach and 30 kg): joints about z,
     links along x, COM at mid-link, I = m l^2 / 12 = 0.0028125 kg m^2 about y and z, 0 about the
     rod's own axis. The arm lies in the xy plane (default gravity along -z gives no joint
     torque); joints are `continuous`, as in planar3.urdf. The tool frame `tip` is the end of
     link 20. Generated for the hyper-redundant scenarios (docs/paper-reproduction.md). -->
<robot name="planar20">
  <link name="base_link"/>
  <joint name="joint1" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint4" type="continuous">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint5" type="continuous">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint6" type="continuous">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint7" type="continuous">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint8" type="continuous">
    <parent link="link7"/>
    <child link="link8"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link8">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint9" type="continuous">
    <parent link="link8"/>
    <child link="link9"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link9">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint10" type="continuous">
    <parent link="link9"/>
    <child link="link10"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link10">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint11" type="continuous">
    <parent link="link10"/>
    <child link="link11"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link11">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint12" type="continuous">
    <parent link="link11"/>
    <child link="link12"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link12">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint13" type="continuous">
    <parent link="link12"/>
    <child link="link13"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link13">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint14" type="continuous">
    <parent link="link13"/>
    <child link="link14"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link14">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint15" type="continuous">
    <parent link="link14"/>
    <child link="link15"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link15">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint16" type="continuous">
    <parent link="link15"/>
    <child link="link16"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link16">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint17" type="continuous">
    <parent link="link16"/>
    <child link="link17"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link17">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint18" type="continuous">
    <parent link="link17"/>
    <child link="link18"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link18">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint19" type="continuous">
    <parent link="link18"/>
    <child link="link19"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link19">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="joint20" type="continuous">
    <parent link="link19"/>
    <child link="link20"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="link20">
    <inertial>
      <origin xyz="0.075 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0028125" iyz="0" izz="0.0028125"/>
    </inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="link20"/>
    <child link="tip"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
