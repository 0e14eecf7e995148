<?xml version="1.0"?>
<!-- Joint j1 is revolute without a <limit>, which URDF requires: urdfdom refuses the file. -->
<robot name="no_limit">
  <link name="base_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l1"/>
</robot>
