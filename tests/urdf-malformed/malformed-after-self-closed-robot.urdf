<?xml version="1.0"?>
<!-- the root closes itself, then broken markup follows (found by cargo fuzz: urdf-rs reads the
     empty robot and ignores the rest) -->
<robot name="defect"/>
  <inertia ixx="0.01" ixz="0 <mass value="1"/>
