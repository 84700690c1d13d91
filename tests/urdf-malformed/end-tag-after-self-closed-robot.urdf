<?xml version="1.0"?>
<!-- the root closes itself, then a stray end tag follows (found by cargo fuzz: urdf-rs reads
     the empty robot and ignores the rest) -->
<robot name="defect"/>
  </link>
</robot>
