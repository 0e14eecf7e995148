<?xml version="1.0"?>
<!-- The Puma 560 of Table 1 of "A Joint-Limits Avoidance Strategy for Arc-Welding Robots" (the
     paper the project implements), rows 1-6, written as URDF joints so that the Puma can be read
     like any URDF robot and checked against KDL built from this same file.

     Table 1 is standard Denavit-Hartenberg: A_i = Rz(theta_i) Tz(b_i) Tx(a_i) Rx(alpha_i), frame
     F_i carrying the axis of joint i+1. As URDF joints: joint i turns about the z axis of
     F_{i-1}, and its origin (from the previous joint's frame) is the fixed part of row i-1,
     Tz(b) Tx(a) Rx(alpha) = <origin xyz="a 0 b" rpy="alpha 0 0">; joint 1 sits on base_link = F_0.
     The fixed part of row 6 leads from joint 6 to the flange link, which is F_6. Table 1 folds
     the generic torch's reach and bend into row 6 (b_6 = 0.7294 m, alpha_6 = pi/6), so this
     "flange" is the paper's F_6, not the Puma's mounting flange; the electrode frame lies 0.2 m
     back along its z axis (row 7, b_7 = -0.2 m, the cell's [tool]).

       row   a [m]     b [m]    alpha [rad]        (Table 1)
        1    0.0       0.0      -pi/2
        2    0.4318    0.0       0
        3   -0.0203    0.1491    pi/2
        4    0.0       0.4330   -pi/2
        5    0.0       0.0       pi/2
        6    0.0       0.7294    pi/6

     Angles are written to 17 significant digits (pi/2 = 1.5707963267948966, pi/6 =
     0.5235987755982988) so that they read back as the same doubles the core's table holds.

     Joint limits: Wang & Chen (1991) as Corke's Robotics Toolbox (mdl_puma560) lists them, mapped
     to Table 1's frames (theta2 = q2 - pi, theta3 = q3 + pi; see puma560_limits() in
     kinematics/include/arcsym/kinematics/robot_model.hpp), in degrees:
       theta1 [-160, 160], theta2 [-225, 45], theta3 [-45, 225],
       theta4 [-110, 170], theta5 [-100, 100], theta6 [-266, 266].
     Velocities: no maker figure is used; these are the project's supervision bounds for the
     Puma (firmware/config/weldctl.toml: 2.0 rad/s for joints 1-3, 4.0 rad/s for joints 4-6).
     Effort is required by URDF but not used by the project: 0. -->
<robot name="puma560">
  <link name="base_link"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -160 .. 160 deg -->
    <limit lower="-2.7925268031909272" upper="2.7925268031909272" effort="0" velocity="2.0"/>
  </joint>
  <link name="link1"/>

  <!-- row 1: a = 0, b = 0, alpha = -pi/2 -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -225 .. 45 deg -->
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="0" velocity="2.0"/>
  </joint>
  <link name="link2"/>

  <!-- row 2: a = 0.4318, b = 0, alpha = 0 -->
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -45 .. 225 deg -->
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" effort="0" velocity="2.0"/>
  </joint>
  <link name="link3"/>

  <!-- row 3: a = -0.0203, b = 0.1491, alpha = pi/2 -->
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.0203 0 0.1491" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -110 .. 170 deg -->
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" effort="0" velocity="4.0"/>
  </joint>
  <link name="link4"/>

  <!-- row 4: a = 0, b = 0.4330, alpha = -pi/2 -->
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4330" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -100 .. 100 deg -->
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" effort="0" velocity="4.0"/>
  </joint>
  <link name="link5"/>

  <!-- row 5: a = 0, b = 0, alpha = pi/2 -->
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- -266 .. 266 deg -->
    <limit lower="-4.6425758103049164" upper="4.6425758103049164" effort="0" velocity="4.0"/>
  </joint>
  <link name="link6"/>

  <!-- row 6: a = 0, b = 0.7294, alpha = pi/6: to F_6 -->
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.7294" rpy="0.5235987755982988 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
