<?xml version="1.0"?>
<!-- Universal Robots UR5e, base_link to tool0 (the tool flange), written by hand from the maker's
     published kinematics for arcsym's cells and its KDL cross-check.

     Source of the lengths and twists: Universal Robots, "Parameters for calculations of
     kinematics and dynamics" (support article 45257, valid for e-Series software 5.1.0),
     https://www.universal-robots.com/how-tos-and-faqs/faq/ur-faq/parameters-for-calculations-of-kinematics-and-dynamics-45257/
     table "UR5e", standard Denavit-Hartenberg, A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),
     theta_i = 0 for every joint (the controller's zero):

       joint   a [m]     d [m]     alpha [rad]
         1     0         0.1625     pi/2
         2    -0.425     0          0
         3    -0.3922    0          0
         4     0         0.1333     pi/2
         5     0         0.0997    -pi/2
         6     0         0.0996     0

     As URDF joints: joint i turns about the z axis of DH frame F_{i-1}; its origin (from the
     previous joint's frame) is the fixed part of row i-1, Tz(d) Tx(a) Rx(alpha) =
     <origin xyz="a 0 d" rpy="alpha 0 0">, and joint 1 sits on base_link = F_0. The fixed part of
     row 6 leads to tool0 = F_6, the tool flange (z out of the flange). These are the DH frames of
     UR's table, not the frames of UR's own ROS description (whose base_link is turned by pi about
     z), so joint values are the controller's. At zero, tool0 lies at (a2 + a3, -(d4 + d6),
     d1 - d5) = (-0.8172, -0.2329, 0.0628) m (checked by the unit tests).

     Source of the joint limits and speeds: Universal Robots e-Series User Manual, UR5e, version
     5.8, technical specifications (as cited by UR's own ROS 2 description,
     UniversalRobots/Universal_Robots_ROS2_Description, config/ur5e/joint_limits.yaml): working
     range +-360 deg and maximum speed 180 deg/s on every joint. The same file notes that the
     elbow cannot physically turn much beyond +-180 deg (the shoulder is in the way); the cell
     narrows it, the URDF keeps the maker's figure. Effort is required by URDF but not used: 0.

     Angles: pi/2 = 1.5707963267948966, 360 deg = 6.283185307179586, 180 deg/s =
     3.141592653589793 rad/s. -->
<robot name="ur5e">
  <link name="base_link"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="shoulder_link"/>

  <!-- row 1: a = 0, d = 0.1625, alpha = pi/2 -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="upper_arm_link"/>

  <!-- row 2: a = -0.425, d = 0, alpha = 0 -->
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="forearm_link"/>

  <!-- row 3: a = -0.3922, d = 0, alpha = 0 -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_1_link"/>

  <!-- row 4: a = 0, d = 0.1333, alpha = pi/2 -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_2_link"/>

  <!-- row 5: a = 0, d = 0.0997, alpha = -pi/2 -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_3_link"/>

  <!-- row 6: a = 0, d = 0.0996, alpha = 0: to the tool flange -->
  <joint name="wrist_3-tool0" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
