<?xml version="1.0"?>
<!-- ABB IRB 1600-10/1.45 (10 kg, 1.45 m reach; spherical wrist), base_link to tool0 (the tool
     flange, ABB's tool0), written by hand for arcsym's cells and its KDL cross-check.

     Maker documents: ABB "Product specification - IRB 1600/1660", document ID 3HAC023604-001
     (revision AQ), and ABB's IRB 1600 data sheet (10 kg / 1.45 m column). Neither document's
     text is in the reference store this was written from; the figures were read through
     ROS-Industrial's abb_irb1600_support (ros-industrial/abb, urdf/irb1600_10_145_macro.xacro),
     whose package.xml states they are taken from that product specification and the ABB data
     sheets, and checked against the zero pose ABB gives (below). Lengths [m]:

       0.4865   base plate to the axis-2 axis (height)            axis 2 on (0.150, 0, 0.4865)
       0.150    axis 1 to axis 2 (horizontal offset)
       0.700    axis 2 to axis 3 (lower arm, vertical at zero)
       0.600    axis 3 to the wrist centre (upper arm, horizontal at zero; no vertical offset)
       0.065    wrist centre to the tool flange

     Zero pose (ABB's calibration position): lower arm vertical, upper arm horizontal, wrist
     straight; tool0 at (0.150 + 0.600 + 0.065, 0, 0.4865 + 0.700) = (0.815, 0, 1.1865) m with
     its z axis (out of the flange) along the base's x axis, i.e. quaternion (w, x, y, z) =
     (0.707107, 0, 0.707107, 0) (checked by the unit tests).

     Axes: 1 about the base z (vertical); 2 and 3 about y (horizontal, parallel); 4 about x (the
     upper arm's axis); 5 about y; 6 about x (the flange normal). Axes 4, 5, 6 meet in the wrist
     centre. Positive directions as in ROS-Industrial's reading of the specification.

     Working range and maximum speed (product specification, "Robot motion", IRB 1600-10/1.45),
     degrees and degrees per second:
       axis 1  -180 .. +180   180        axis 4  -200 .. +200   385
       axis 2   -90 .. +120   180        axis 5  -115 .. +115   400
       axis 3  -245 ..  +65   185        axis 6  -400 .. +400   460
     Axis 2 reaches +150 deg only with axis 1 restricted; the default +120 is used. Axis 6's
     default +-400 deg (the controller allows more turns as an option). Effort is required by URDF
     but not used: 0. -->
<robot name="irb1600_10_145">
  <link name="base_link"/>

  <joint name="axis_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -180 .. 180 deg, 180 deg/s -->
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link_1"/>

  <joint name="axis_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.150 0 0.4865" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -90 .. 120 deg, 180 deg/s -->
    <limit lower="-1.5707963267948966" upper="2.0943951023931953" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link_2"/>

  <joint name="axis_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.700" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -245 .. 65 deg, 185 deg/s -->
    <limit lower="-4.276056667386108" upper="1.1344640137963142" effort="0" velocity="3.2288591161895095"/>
  </joint>
  <link name="link_3"/>

  <!-- Axis 4's frame is placed at the wrist centre (any point of its axis would do). -->
  <joint name="axis_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.600 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <!-- -200 .. 200 deg, 385 deg/s -->
    <limit lower="-3.490658503988659" upper="3.490658503988659" effort="0" velocity="6.719517620178169"/>
  </joint>
  <link name="link_4"/>

  <joint name="axis_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -115 .. 115 deg, 400 deg/s -->
    <limit lower="-2.007128639793479" upper="2.007128639793479" effort="0" velocity="6.981317007977318"/>
  </joint>
  <link name="link_5"/>

  <joint name="axis_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0.065 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <!-- -400 .. 400 deg, 460 deg/s -->
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="0" velocity="8.028514559173916"/>
  </joint>
  <link name="link_6"/>

  <!-- The flange frame with ABB's tool0 orientation: z out of the flange (link_6's x), x down
       at zero (turned by +90 deg about y). -->
  <joint name="link_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool0"/>
</robot>
