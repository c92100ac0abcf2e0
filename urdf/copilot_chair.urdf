<?xml version="1.0"?>
<!--
  CoPilot testbed chair: a Quantum Q6 Edge-class mid-wheel-drive powered wheelchair
  with a seated user and two portrait-mounted (rolled 90 deg) structured-light depth sensors.

  Frames (DESIGN.md): base_footprint is the vehicle frame: x forward, y left, z up,
  origin on the ground midway between the drive wheels. Sensor optical frames
  (*_depth_optical): z forward, x right, y down.

  Overall: 0.99 m long (x -0.495 .. 0.495), 0.61 m wide at the drive wheels
  (tyre outer faces at y = +-0.305), drive wheels 0.33 m diameter at mid-length,
  4 swivel casters (two front, two rear). Chair 133.4 kg with batteries (sum of the link masses); user 80 kg.
  Sensor intrinsics, serials and encoder resolution: copilot_chair.yaml, keyed by link name.
-->
<robot name="copilot_chair">
  <material name="frame_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="tyre_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="seat_blue"><color rgba="0.15 0.2 0.45 1"/></material>
  <material name="skin"><color rgba="0.8 0.65 0.55 1"/></material>
  <material name="sensor_black"><color rgba="0.05 0.05 0.05 1"/></material>

  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.165" rpy="0 0 0"/>
  </joint>
  <!-- Power base: frame, batteries, motors and electronics. -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.0575 0 0.0700" rpy="0 0 0"/>
      <mass value="100.0"/>
      <inertia ixx="2.6708" ixy="0" ixz="0" iyy="7.2877" iyz="0" izz="8.1435"/>
    </inertial>
    <visual>
      <origin xyz="-0.0575 0 0.0700" rpy="0 0 0"/>
      <geometry><box size="0.875 0.460 0.330"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.0575 0 0.0700" rpy="0 0 0"/>
      <geometry><box size="0.875 0.460 0.330"/></geometry>
    </collision>
  </link>
  <joint name="seat_joint" type="fixed">
    <parent link="base_link"/>
    <child link="seat"/>
    <origin xyz="-0.04 0 0.315" rpy="0 0 0"/>
  </joint>
  <!-- Seat cushion and backrest (seat-to-floor 0.52 m). -->
  <link name="seat">
    <inertial>
      <origin xyz="-0.05 0 0.1" rpy="0 0 0"/>
      <mass value="15.0"/>
      <inertia ixx="0.4250" ixy="0" ixz="0" iyy="0.4250" iyz="0" izz="0.6250"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.500 0.480 0.080"/></geometry>
      <material name="seat_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.500 0.480 0.080"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.25 0 0.31" rpy="0 0 0"/>
      <geometry><box size="0.080 0.460 0.550"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.25 0 0.31" rpy="0 0 0"/>
      <geometry><box size="0.080 0.460 0.550"/></geometry>
      <material name="seat_blue"/>
    </visual>
  </link>
  <joint name="left_armrest_joint" type="fixed">
    <parent link="seat"/>
    <child link="left_armrest"/>
    <origin xyz="0.105 0.250 0.22" rpy="0 0 0"/>
  </joint>
  <link name="left_armrest">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0234" iyz="0" izz="0.0236"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.430 0.060 0.050"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.430 0.060 0.050"/></geometry>
    </collision>
  </link>
  <joint name="right_armrest_joint" type="fixed">
    <parent link="seat"/>
    <child link="right_armrest"/>
    <origin xyz="0.105 -0.250 0.22" rpy="0 0 0"/>
  </joint>
  <link name="right_armrest">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0234" iyz="0" izz="0.0236"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.430 0.060 0.050"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.430 0.060 0.050"/></geometry>
    </collision>
  </link>
  <joint name="footrest_joint" type="fixed">
    <parent link="base_link"/>
    <child link="footrest"/>
    <origin xyz="0.4375 0 -0.09" rpy="0 0 0"/>
  </joint>
  <!-- Footplate (the front-most part of the chair). -->
  <link name="footrest">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0406" ixy="0" ixz="0" iyy="0.0039" iyz="0" izz="0.0433"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.400 0.050"/></geometry>
      <material name="frame_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.115 0.400 0.050"/></geometry>
    </collision>
  </link>
  <joint name="seated_user_joint" type="fixed">
    <parent link="seat"/>
    <child link="seated_user"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
  </joint>
  <!-- The seated user (80 kg): thighs, torso and head, lower legs and feet on the footplate. -->
  <link name="seated_user">
    <inertial>
      <origin xyz="-0.05 0 0.30" rpy="0 0 0"/>
      <mass value="80.0"/>
      <inertia ixx="9.0000" ixy="0" ixz="0" iyy="9.0000" iyz="0" izz="2.5000"/>
    </inertial>
    <collision>
      <origin xyz="0.06 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.440 0.400 0.160"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.12 0 0.43" rpy="0 0 0"/>
      <geometry><box size="0.220 0.400 0.540"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.10 0 0.83" rpy="0 0 0"/>
      <geometry><sphere radius="0.11"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.36 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.160 0.340 0.460"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.12 0 0.43" rpy="0 0 0"/>
      <geometry><box size="0.220 0.400 0.540"/></geometry>
      <material name="skin"/>
    </visual>
  </link>
  <joint name="left_drive_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_drive_wheel"/>
    <origin xyz="0 0.270 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="60" velocity="14"/>
  </joint>
  <link name="left_drive_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0289" ixy="0" ixz="0" iyy="0.0545" iyz="0" izz="0.0289"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.165" length="0.07"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.165" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="right_drive_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_drive_wheel"/>
    <origin xyz="0 -0.270 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="60" velocity="14"/>
  </joint>
  <link name="right_drive_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0289" ixy="0" ixz="0" iyy="0.0545" iyz="0" izz="0.0289"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.165" length="0.07"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.165" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="front_left_caster_swivel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_left_caster_fork"/>
    <origin xyz="0.330 0.190 0.035" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="front_left_caster_fork">
    <inertial>
      <origin xyz="-0.02 0 -0.06" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="front_left_caster_wheel_joint" type="continuous">
    <parent link="front_left_caster_fork"/>
    <child link="front_left_caster_wheel"/>
    <origin xyz="-0.040 0 -0.124" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="front_left_caster_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="front_right_caster_swivel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="front_right_caster_fork"/>
    <origin xyz="0.330 -0.190 0.035" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="front_right_caster_fork">
    <inertial>
      <origin xyz="-0.02 0 -0.06" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="front_right_caster_wheel_joint" type="continuous">
    <parent link="front_right_caster_fork"/>
    <child link="front_right_caster_wheel"/>
    <origin xyz="-0.040 0 -0.124" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="front_right_caster_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_caster_swivel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_caster_fork"/>
    <origin xyz="-0.360 0.190 0.035" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rear_left_caster_fork">
    <inertial>
      <origin xyz="-0.02 0 -0.06" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="rear_left_caster_wheel_joint" type="continuous">
    <parent link="rear_left_caster_fork"/>
    <child link="rear_left_caster_wheel"/>
    <origin xyz="-0.040 0 -0.124" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="rear_left_caster_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_caster_swivel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_caster_fork"/>
    <origin xyz="-0.360 -0.190 0.035" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rear_right_caster_fork">
    <inertial>
      <origin xyz="-0.02 0 -0.06" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="rear_right_caster_wheel_joint" type="continuous">
    <parent link="rear_right_caster_fork"/>
    <child link="rear_right_caster_wheel"/>
    <origin xyz="-0.040 0 -0.124" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="rear_right_caster_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963268 0 0"/>
      <geometry><cylinder radius="0.076" length="0.04"/></geometry>
    </collision>
  </link>
  <!-- Left depth sensor (Carmine 1.09 class) on the front of the left armrest:
       rolled 90 deg about its optical axis (portrait), pitched 10 deg down, yawed 10 deg outward. -->
  <joint name="left_depth_joint" type="fixed">
    <parent link="base_link"/>
    <child link="left_depth_link"/>
    <origin xyz="0.300 0.270 0.635" rpy="1.5707963268 0.1745329252 0.1745329252"/>
  </joint>
  <link name="left_depth_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0000" iyz="0" izz="0.0006"/>
    </inertial>
    <visual>
      <origin xyz="-0.0175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.035 0.180 0.025"/></geometry>
      <material name="sensor_black"/>
    </visual>
    <collision>
      <origin xyz="-0.0175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.035 0.180 0.025"/></geometry>
    </collision>
  </link>
  <joint name="left_depth_optical_joint" type="fixed">
    <parent link="left_depth_link"/>
    <child link="left_depth_optical"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 -1.5707963268"/>
  </joint>
  <link name="left_depth_optical"/>
  <!-- Right depth sensor (Carmine 1.09 class) on the front of the right armrest:
       rolled 90 deg about its optical axis (portrait), pitched 10 deg down, yawed 10 deg outward. -->
  <joint name="right_depth_joint" type="fixed">
    <parent link="base_link"/>
    <child link="right_depth_link"/>
    <origin xyz="0.300 -0.270 0.635" rpy="1.5707963268 0.1745329252 -0.1745329252"/>
  </joint>
  <link name="right_depth_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0000" iyz="0" izz="0.0006"/>
    </inertial>
    <visual>
      <origin xyz="-0.0175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.035 0.180 0.025"/></geometry>
      <material name="sensor_black"/>
    </visual>
    <collision>
      <origin xyz="-0.0175 0 0" rpy="0 0 0"/>
      <geometry><box size="0.035 0.180 0.025"/></geometry>
    </collision>
  </link>
  <joint name="right_depth_optical_joint" type="fixed">
    <parent link="right_depth_link"/>
    <child link="right_depth_optical"/>
    <origin xyz="0 0 0" rpy="-1.5707963268 0 -1.5707963268"/>
  </joint>
  <link name="right_depth_optical"/>
</robot>
