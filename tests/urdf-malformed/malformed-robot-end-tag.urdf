<?xml version="1.0"?>
<!-- the root's end tag has junk after its name (found by cargo fuzz: urdf-rs reads the robot,
     because RustyXML closes the element at the name and stops reading) -->
<robot name="defect">
  <link name="base"/>
</robot ??>
