<?xml version="1.0"?>
<!-- Generated from robots/hexmove_urdf/robot.yaml by `python -m testbench.sim.urdf_gen`; do not edit by hand. -->
<robot name="hexmove_trigger_a">
  <material name="body_grey"><color rgba="0.25 0.27 0.30 1"/></material>
  <material name="wheel_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="marker_orange"><color rgba="0.95 0.45 0.10 1"/></material>
  <material name="mast_silver"><color rgba="0.70 0.72 0.75 1"/></material>
  <material name="sensor_black"><color rgba="0.05 0.05 0.06 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <mass value="17.8"/>
      <inertia ixx="0.543048" ixy="0" ixz="0" iyy="0.543048" iyz="0" izz="0.801"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.31"/></geometry>
      <material name="body_grey"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 0.355" rpy="0 0 0"/>
      <geometry><box size="0.06 0.12 0.01"/></geometry>
      <material name="marker_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.31"/></geometry>
    </collision>
  </link>
  <link name="wheel_0_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.008487" ixy="0" ixz="0" iyy="0.00479" iyz="0" izz="0.00479"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.103" length="0.064"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.068 0.02 0.1648"/></geometry>
      <material name="marker_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.103" length="0.064"/></geometry>
    </collision>
  </link>
  <joint name="wheel_0_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_0_link"/>
    <origin xyz="0.1635 0.28319 0.103" rpy="0 0 1.047198"/>
    <axis xyz="-1 0 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wheel_1_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.008487" ixy="0" ixz="0" iyy="0.00479" iyz="0" izz="0.00479"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.103" length="0.064"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.068 0.02 0.1648"/></geometry>
      <material name="marker_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.103" length="0.064"/></geometry>
    </collision>
  </link>
  <joint name="wheel_1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_1_link"/>
    <origin xyz="-0.327 0 0.103" rpy="0 0 3.141593"/>
    <axis xyz="-1 0 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wheel_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.008487" ixy="0" ixz="0" iyy="0.00479" iyz="0" izz="0.00479"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.103" length="0.064"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.068 0.02 0.1648"/></geometry>
      <material name="marker_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder radius="0.103" length="0.064"/></geometry>
    </collision>
  </link>
  <joint name="wheel_2_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_2_link"/>
    <origin xyz="0.1635 -0.28319 0.103" rpy="0 0 -1.047198"/>
    <axis xyz="-1 0 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="mast_link">
    <inertial>
      <origin xyz="0 0 0.255" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.006532" ixy="0" ixz="0" iyy="0.006532" iyz="0" izz="0.00006"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.255" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.51"/></geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.255" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.51"/></geometry>
    </collision>
  </link>
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast_link"/>
    <origin xyz="0.08 0 0.35" rpy="0 0 0"/>
  </joint>
  <link name="camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000382" ixy="0" ixz="0" iyy="0.000045" iyz="0" izz="0.000382"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.12 0.03"/></geometry>
      <material name="sensor_black"/>
    </visual>
  </link>
  <joint name="camera_link_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.12 0 0.88" rpy="0 0 0"/>
  </joint>
  <link name="camera_optical_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="camera_optical_frame_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.570796 0 -1.570796"/>
  </joint>
  <link name="t265_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.055"/>
      <inertia ixx="0.000056" ixy="0" ixz="0" iyy="0.000003" iyz="0" izz="0.000054"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0125 0.108 0.0245"/></geometry>
      <material name="sensor_black"/>
    </visual>
  </link>
  <joint name="t265_link_joint" type="fixed">
    <parent link="base_link"/>
    <child link="t265_link"/>
    <origin xyz="0.15 0 0.45" rpy="0 0 0"/>
  </joint>
</robot>
