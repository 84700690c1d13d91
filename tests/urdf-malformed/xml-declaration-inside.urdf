<?xml version="1.0"?>
<!-- a second XML declaration inside the robot (found by cargo fuzz; XML allows one, first) -->
<robot name="defect">
  <link name="base"/>
  <?xml version="1.0"?>
</robot>
