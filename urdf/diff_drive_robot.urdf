<?xml version="1.0"?>
<!-- A small differential-drive robot: two driven wheels on one axle (wheel radius 0.05 m,
     separation 0.30 m, as in config/robot.yaml) and a passive caster behind. base_link is the
     middle of the wheel axle (SPEC §1: O_R), x forward, z up, at wheel-axle height. Plain URDF
     (no xacro: Debian does not package it). -->
<robot name="diff_drive_robot">
  <material name="body_blue"><color rgba="0.15 0.35 0.75 1.0"/></material>
  <material name="wheel_black"><color rgba="0.1 0.1 0.1 1.0"/></material>
  <material name="caster_grey"><color rgba="0.6 0.6 0.6 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="-0.03 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.17" length="0.06"/></geometry>
      <material name="body_blue"/>
    </visual>
    <visual>
      <!-- A nose marks the front. -->
      <origin xyz="0.12 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.01"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="-0.03 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.17" length="0.06"/></geometry>
    </collision>
    <!-- No <inertial> on the root link: KDL (robot_state_publisher) cannot use one there, and
         nothing here simulates dynamics from the URDF. -->
  </link>

  <link name="left_wheel_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.025"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.025"/></geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.00013" ixy="0" ixz="0" iyy="0.00025" iyz="0" izz="0.00013"/>
    </inertial>
  </link>

  <link name="right_wheel_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.025"/></geometry>
      <material name="wheel_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.025"/></geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.00013" ixy="0" ixz="0" iyy="0.00025" iyz="0" izz="0.00013"/>
    </inertial>
  </link>

  <link name="caster_link">
    <visual>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="caster_grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/>
    </inertial>
  </link>

  <!-- Wheel joints: the axis is +y, so a positive joint speed drives the robot forward. -->
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel_link"/>
    <origin xyz="0 0.15 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel_link"/>
    <origin xyz="0 -0.15 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_link"/>
    <origin xyz="-0.15 0 -0.025" rpy="0 0 0"/>
  </joint>

  <!-- Planar laser scanner (the simulator's /scan). Its x, y, yaw must equal the simulator's
       laser_x, laser_y, laser_yaw (config/simulator.yaml). -->
  <link name="laser_link">
    <visual>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
      <material name="wheel_black"/>
    </visual>
  </link>

  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser_link"/>
    <origin xyz="0.1 0 0.08" rpy="0 0 0"/>
  </joint>
</robot>
