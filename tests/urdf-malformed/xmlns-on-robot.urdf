<?xml version="1.0"?>
<!-- namespace declarations on <robot> and gazebo elements in those namespaces, as in the PR2
     description (xmlns:joint for <joint:hinge>): declarations are not attributes of the robot -->
<robot name="defect" xmlns:xacro="http://www.ros.org/wiki/xacro"
       xmlns:joint="http://playerstage.sourceforge.net/gazebo/xmlschema/#slider"
       xmlns:controller="http://playerstage.sourceforge.net/gazebo/xmlschema/#controller">
  <link name="base"/>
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
  <gazebo>
    <joint:hinge name="j1_hinge">
      <body1>base</body1>
      <body2>link1</body2>
    </joint:hinge>
    <controller:gazebo_ros_p3d name="p3d" plugin="libgazebo_ros_p3d.so"/>
  </gazebo>
</robot>
