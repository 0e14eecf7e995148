<?xml version="1.0"?>
<!-- A made-up six-axis arm for the URDF reader's tests: nothing here is a real robot. It carries
     what real descriptions carry and the reader must see through: fixed joints at the base, in
     the middle of the chain and two at its end; branches off the chain (a camera on the forearm
     and a second, moving arm on the base); meshes, inertials, materials, <transmission>,
     <ros2_control> and <gazebo> blocks; non-trivial rpy everywhere, tilted and unnormalised axes
     and one continuous joint. Lengths in metres, angles in radians. -->
<robot name="test_arm">
  <material name="grey">
    <color rgba="0.6 0.6 0.6 1"/>
  </material>

  <link name="base_link"/>

  <joint name="base_mount" type="fixed">
    <parent link="base_link"/>
    <child link="pedestal"/>
    <origin xyz="0.05 -0.02 0.30" rpy="0.02 -0.03 0.4"/>
  </joint>

  <link name="pedestal">
    <visual>
      <geometry><mesh filename="package://test_arm/meshes/pedestal.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.3"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.06"/>
    </inertial>
  </link>

  <joint name="j1" type="revolute">
    <parent link="pedestal"/>
    <child link="link1"/>
    <origin xyz="0 0 0.12" rpy="0 0 0.1"/>
    <axis xyz="0.05 0.02 1"/>
    <limit lower="-2.9" upper="2.9" effort="150" velocity="2.5"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>

  <link name="link1">
    <visual>
      <geometry><mesh filename="package://test_arm/meshes/link1.dae"/></geometry>
    </visual>
    <inertial>
      <mass value="6.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.02"/>
    </inertial>
  </link>

  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.15 0.08 0.2" rpy="1.5707963267948966 0.1 -0.05"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9" upper="1.6" effort="150" velocity="2.0"/>
    <safety_controller soft_lower_limit="-1.8" soft_upper_limit="1.5" k_position="100" k_velocity="40"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>
    </inertial>
  </link>

  <!-- A fixed joint in the middle of the chain: an extension tube bolted to the upper arm. -->
  <joint name="upper_arm_extension" type="fixed">
    <parent link="link2"/>
    <child link="link2_tube"/>
    <origin xyz="0.40 0 0" rpy="0 0 0.3"/>
  </joint>

  <link name="link2_tube">
    <visual>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </visual>
  </link>

  <joint name="j3" type="revolute">
    <parent link="link2_tube"/>
    <child link="link3"/>
    <origin xyz="0.05 0.01 0.02" rpy="0 0 -0.3"/>
    <axis xyz="0 0.1 1"/>
    <limit lower="-2.5" upper="2.5" effort="80" velocity="2.2"/>
  </joint>

  <link name="link3"/>

  <!-- A branch: a camera on the forearm. -->
  <joint name="camera_mount" type="fixed">
    <parent link="link3"/>
    <child link="camera_link"/>
    <origin xyz="0.1 0.05 0.08" rpy="0 0.5 0"/>
  </joint>

  <link name="camera_link">
    <visual>
      <geometry><mesh filename="package://test_arm/meshes/camera.stl"/></geometry>
    </visual>
  </link>

  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <link name="camera_optical_frame"/>

  <joint name="j4" type="continuous">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.35 0 0.06" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="4.0"/>
  </joint>

  <link name="link4"/>

  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.11" rpy="-1.5707963267948966 0 0.2"/>
    <axis xyz="0.3 0 1"/>
    <limit lower="-2.1" upper="2.1" effort="30" velocity="4.5"/>
  </joint>

  <link name="link5"/>

  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0.02 0.09" rpy="0.7 -0.2 0.1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-6.0" upper="6.0" effort="20" velocity="6.0"/>
  </joint>

  <link name="link6">
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>

  <!-- Two fixed joints at the end of the chain: the flange, then the ROS tool0 frame on it. -->
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.035" rpy="0 0 1.2"/>
  </joint>

  <link name="flange"/>

  <joint name="tool0_joint" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0.001 -0.002 0.01" rpy="0.3 0.2 -0.1"/>
  </joint>

  <link name="tool0"/>

  <!-- A branch that moves: a second, one-joint arm on the pedestal. -->
  <joint name="aux_j1" type="revolute">
    <parent link="pedestal"/>
    <child link="aux_link"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>

  <link name="aux_link"/>

  <joint name="aux_slide" type="prismatic">
    <parent link="aux_link"/>
    <child link="aux_carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="10" velocity="0.2"/>
  </joint>

  <link name="aux_carriage"/>

  <transmission name="j1_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface></joint>
    <actuator name="j1_motor"><mechanicalReduction>101</mechanicalReduction></actuator>
  </transmission>

  <ros2_control name="test_arm_system" type="system">
    <hardware>
      <plugin>mock_components/GenericSystem</plugin>
    </hardware>
    <joint name="j1">
      <command_interface name="position"/>
      <state_interface name="position"/>
    </joint>
  </ros2_control>

  <gazebo reference="link1">
    <material>Gazebo/Grey</material>
  </gazebo>
  <gazebo>
    <plugin name="gazebo_ros2_control" filename="libgazebo_ros2_control.so"/>
  </gazebo>
</robot>
