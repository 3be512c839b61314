<?xml version="1.0"?>
<!--
  TORO-like humanoid (approximation of DLR TORO; the real model is not public).
  See README.md in this directory for sources, conventions and approximations.
  Frame convention: x forward, y left, z up. All joints at zero: straight legs, arms hanging.
  Pelvis is the floating base (root link, no world link).
  Units: m, kg, rad, N m, rad/s.
-->
<robot name="toro">

  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="blue"><color rgba="0.2 0.3 0.6 1"/></material>
  <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>

  <!-- ======================= pelvis (floating base) ======================= -->
  <link name="pelvis">
    <!-- root link / floating base; hip drives and hip electronics -->
    <inertial>
      <!-- inertia: uniform solid box 0.2 x 0.28 x 0.14 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="9.1"/>
      <inertia ixx="0.074317" ixy="0" ixz="0" iyy="0.045197" iyz="0" izz="0.089787"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.28 0.14"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="pelvis_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.28 0.14"/></geometry>
    </collision>
  </link>

  <!-- ======================= left leg ======================= -->
  <joint name="l_hip_yaw" type="revolute">
    <!-- + turns the toes towards +y (left) -->
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.095 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.8" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_hip_yaw_link">
    <!-- intermediate link hip yaw -> hip roll; visual only, no collision -->
    <inertial>
      <!-- inertia: uniform solid box 0.08 x 0.08 x 0.06 m, centred at the COM -->
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000833" ixy="0" ixz="0" iyy="0.000833" iyz="0" izz="0.001067"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <!-- + moves the foot towards +y (left abduction / right adduction) -->
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.45" upper="0.8" effort="130" velocity="3.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_hip_roll_link">
    <!-- intermediate link hip roll -> hip pitch (axes intersect at the hip centre); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.1 x 0.08 x 0.08 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001280" ixy="0" ixz="0" iyy="0.001640" iyz="0" izz="0.001640"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.07 0.07"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <!-- - swings the leg forward (hip flexion), + backward (extension) -->
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="0.6" effort="160" velocity="3.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_thigh">
    <!-- collision cylinder along the thigh axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.065 m, l=0.4 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.18" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.100727" ixy="0" ixz="0" iyy="0.100727" iyz="0" izz="0.014788"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.26"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="l_thigh_cyl">
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.26"/></geometry>
    </collision>
  </link>
  <joint name="l_knee" type="revolute">
    <!-- + bends the knee (shank swings backward); 0 = straight leg -->
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="180" velocity="3.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_shank">
    <!-- collision cylinder along the shank axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.05 m, l=0.4 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <mass value="3.8"/>
      <inertia ixx="0.053042" ixy="0" ixz="0" iyy="0.053042" iyz="0" izz="0.004750"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.28"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="l_shank_cyl">
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.28"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <!-- + toes down (plantarflexion), - toes up (dorsiflexion) -->
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.9" upper="0.7" effort="110" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_ankle_link">
    <!-- intermediate link ankle pitch -> ankle roll (axes intersect); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.06 x 0.06 x 0.06 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000300" ixy="0" ixz="0" iyy="0.000300" iyz="0" izz="0.000300"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <!-- + rotates the sole about +x (left edge of the foot goes up) -->
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_foot">
    <!-- foot incl. ankle F/T sensor; collision box bottom face = sole (0.20 x 0.10 m), 0.08 m below the ankle axes -->
    <inertial>
      <!-- inertia: uniform solid box 0.2 x 0.1 x 0.06 m, centred at the COM -->
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001700" ixy="0" ixz="0" iyy="0.005450" iyz="0" izz="0.006250"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.06"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="l_foot_sole">
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.06"/></geometry>
    </collision>
  </link>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0.03 0 -0.08" rpy="0 0 0"/>
  </joint>
  <link name="l_sole">
    <!-- centre of the sole rectangle, z up into the foot, x forward (frame only, no inertial) -->
  </link>
  <joint name="l_ankle_ft_joint" type="fixed">
    <parent link="l_foot"/>
    <child link="l_ankle_ft"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_ankle_ft">
    <!-- 6-axis ankle F/T sensor frame at the ankle axes intersection, aligned with the foot (frame only, no inertial) -->
  </link>

  <!-- ======================= right leg ======================= -->
  <joint name="r_hip_yaw" type="revolute">
    <!-- + turns the toes towards +y (left) -->
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.095 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.5" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_hip_yaw_link">
    <!-- intermediate link hip yaw -> hip roll; visual only, no collision -->
    <inertial>
      <!-- inertia: uniform solid box 0.08 x 0.08 x 0.06 m, centred at the COM -->
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000833" ixy="0" ixz="0" iyy="0.000833" iyz="0" izz="0.001067"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <!-- + moves the foot towards +y (left abduction / right adduction) -->
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.45" effort="130" velocity="3.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_hip_roll_link">
    <!-- intermediate link hip roll -> hip pitch (axes intersect at the hip centre); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.1 x 0.08 x 0.08 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001280" ixy="0" ixz="0" iyy="0.001640" iyz="0" izz="0.001640"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.08 0.07 0.07"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <!-- - swings the leg forward (hip flexion), + backward (extension) -->
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="0.6" effort="160" velocity="3.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_thigh">
    <!-- collision cylinder along the thigh axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.065 m, l=0.4 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.18" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.100727" ixy="0" ixz="0" iyy="0.100727" iyz="0" izz="0.014788"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.26"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="r_thigh_cyl">
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.26"/></geometry>
    </collision>
  </link>
  <joint name="r_knee" type="revolute">
    <!-- + bends the knee (shank swings backward); 0 = straight leg -->
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="180" velocity="3.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_shank">
    <!-- collision cylinder along the shank axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.05 m, l=0.4 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <mass value="3.8"/>
      <inertia ixx="0.053042" ixy="0" ixz="0" iyy="0.053042" iyz="0" izz="0.004750"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.28"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="r_shank_cyl">
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.28"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <!-- + toes down (plantarflexion), - toes up (dorsiflexion) -->
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.9" upper="0.7" effort="110" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_ankle_link">
    <!-- intermediate link ankle pitch -> ankle roll (axes intersect); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.06 x 0.06 x 0.06 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000300" ixy="0" ixz="0" iyy="0.000300" iyz="0" izz="0.000300"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <!-- + rotates the sole about +x (left edge of the foot goes up) -->
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_foot">
    <!-- foot incl. ankle F/T sensor; collision box bottom face = sole (0.20 x 0.10 m), 0.08 m below the ankle axes -->
    <inertial>
      <!-- inertia: uniform solid box 0.2 x 0.1 x 0.06 m, centred at the COM -->
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001700" ixy="0" ixz="0" iyy="0.005450" iyz="0" izz="0.006250"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.06"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="r_foot_sole">
      <origin xyz="0.03 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.06"/></geometry>
    </collision>
  </link>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0.03 0 -0.08" rpy="0 0 0"/>
  </joint>
  <link name="r_sole">
    <!-- centre of the sole rectangle, z up into the foot, x forward (frame only, no inertial) -->
  </link>
  <joint name="r_ankle_ft_joint" type="fixed">
    <parent link="r_foot"/>
    <child link="r_ankle_ft"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_ankle_ft">
    <!-- 6-axis ankle F/T sensor frame at the ankle axes intersection, aligned with the foot (frame only, no inertial) -->
  </link>

  <!-- ======================= waist / torso ======================= -->
  <joint name="waist_yaw" type="revolute">
    <!-- + turns the torso towards +y (left) -->
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="120" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="torso">
    <!-- upper body incl. batteries, computers, power electronics and IMU -->
    <inertial>
      <!-- inertia: uniform solid box 0.24 x 0.32 x 0.36 m, centred at the COM -->
      <origin xyz="-0.01 0 0.19" rpy="0 0 0"/>
      <mass value="18"/>
      <inertia ixx="0.348000" ixy="0" ixz="0" iyy="0.280800" iyz="0" izz="0.240000"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0.19" rpy="0 0 0"/>
      <geometry><box size="0.24 0.32 0.36"/></geometry>
      <material name="blue"/>
    </visual>
    <collision name="torso_box">
      <origin xyz="-0.01 0 0.19" rpy="0 0 0"/>
      <geometry><box size="0.24 0.32 0.36"/></geometry>
    </collision>
  </link>

  <!-- ======================= neck / head ======================= -->
  <joint name="neck_yaw" type="revolute">
    <!-- + turns the head towards +y (left) -->
    <parent link="torso"/>
    <child link="neck_link"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="15" velocity="5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="neck_link">
    <!-- intermediate link neck yaw -> neck pitch; visual only -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.03 m, l=0.05 m, axis z, centred at the COM -->
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000217" ixy="0" ixz="0" iyy="0.000217" iyz="0" izz="0.000225"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="neck_pitch" type="revolute">
    <!-- + tilts the head down (look down), - up -->
    <parent link="neck_link"/>
    <child link="head"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.9" effort="15" velocity="5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="head">
    <!-- head incl. Xtion-like depth camera (the camera bar is visual only, it lies inside head_box) -->
    <inertial>
      <!-- inertia: uniform solid box 0.22 x 0.17 x 0.2 m, centred at the COM -->
      <origin xyz="0.02 0 0.12" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.013780" ixy="0" ixz="0" iyy="0.017680" iyz="0" izz="0.015460"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.22 0.17 0.2"/></geometry>
      <material name="grey"/>
    </visual>
    <visual>
      <origin xyz="0.115 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.03 0.18 0.045"/></geometry>
      <material name="black"/>
    </visual>
    <collision name="head_box">
      <origin xyz="0.02 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.22 0.17 0.2"/></geometry>
    </collision>
  </link>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head"/>
    <child link="head_camera"/>
    <!-- pitched down by 1.0 rad (57 deg): with the neck straight the view spans the ground from
         about 0.4 m to 2.7 m in front of the feet, what a walking robot needs; configured here -->
    <origin xyz="0.125 0 0.1" rpy="0 1.0 0"/>
  </joint>
  <link name="head_camera">
    <!-- Asus Xtion-like depth camera body frame, x forward (viewing direction), y left, z up (frame only, no inertial) -->
  </link>
  <joint name="head_camera_optical_joint" type="fixed">
    <parent link="head_camera"/>
    <child link="head_camera_optical"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="head_camera_optical">
    <!-- ROS optical frame: z forward, x right, y down (frame only, no inertial) -->
  </link>

  <!-- ======================= left arm ======================= -->
  <joint name="l_shoulder_pitch" type="revolute">
    <!-- - raises the arm forward (flexion), + swings it backward -->
    <parent link="torso"/>
    <child link="l_shoulder_pitch_link"/>
    <origin xyz="0 0.225 0.35" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="1" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_shoulder_pitch_link">
    <!-- intermediate link shoulder pitch -> roll (shoulder axes intersect); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.08 x 0.08 x 0.08 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001280" ixy="0" ixz="0" iyy="0.001280" iyz="0" izz="0.001280"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.07"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="l_shoulder_roll" type="revolute">
    <!-- + moves the hand towards +y (left abduction / right adduction) -->
    <parent link="l_shoulder_pitch_link"/>
    <child link="l_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="2.8" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_shoulder_roll_link">
    <!-- intermediate link shoulder roll -> yaw; visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.08 x 0.08 x 0.1 m, centred at the COM -->
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001640" ixy="0" ixz="0" iyy="0.001640" iyz="0" izz="0.001280"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="l_shoulder_yaw" type="revolute">
    <!-- rotation about the upper-arm axis; + turns a bent forearm towards +y -->
    <parent link="l_shoulder_roll_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="45" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_upper_arm">
    <!-- collision cylinder along the upper-arm axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.045 m, l=0.3 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.022417" ixy="0" ixz="0" iyy="0.022417" iyz="0" izz="0.002835"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.2"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="l_upper_arm_cyl">
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow" type="revolute">
    <!-- - bends the elbow (forearm swings forward); 0 = straight arm -->
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0" effort="40" velocity="4.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_forearm">
    <!-- collision cylinder along the forearm axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.04 m, l=0.26 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.009653" ixy="0" ixz="0" iyy="0.009653" iyz="0" izz="0.001280"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.18"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="l_forearm_cyl">
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.18"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_yaw" type="revolute">
    <!-- rotation about the forearm axis (pronation/supination) -->
    <parent link="l_forearm"/>
    <child link="l_wrist_link"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="25" velocity="5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_wrist_link">
    <!-- intermediate link wrist yaw -> wrist pitch (axes intersect); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.05 x 0.05 x 0.05 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000208" ixy="0" ixz="0" iyy="0.000208" iyz="0" izz="0.000208"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.045 0.045"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="l_wrist_pitch" type="revolute">
    <!-- - bends the hand forward, + backward -->
    <parent link="l_wrist_link"/>
    <child link="l_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="25" velocity="5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="l_hand">
    <!-- simple hand; palm faces the body (-y) at the zero pose -->
    <inertial>
      <!-- inertia: uniform solid box 0.09 x 0.04 x 0.14 m, centred at the COM -->
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.001237" ixy="0" ixz="0" iyy="0.001616" iyz="0" izz="0.000566"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="l_hand_sph">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_ft_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_wrist_ft"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_wrist_ft">
    <!-- wrist F/T / wrench frame at the wrist axes intersection, aligned with the hand (frame only, no inertial) -->
  </link>
  <joint name="l_grasp_joint" type="fixed">
    <parent link="l_hand"/>
    <child link="l_grasp"/>
    <origin xyz="0 0 -0.08" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="l_grasp">
    <!-- grasp point at the hand centre; z = palm normal (out of the palm, towards the body at zero pose), x forward (frame only, no inertial) -->
  </link>

  <!-- ======================= right arm ======================= -->
  <joint name="r_shoulder_pitch" type="revolute">
    <!-- - raises the arm forward (flexion), + swings it backward -->
    <parent link="torso"/>
    <child link="r_shoulder_pitch_link"/>
    <origin xyz="0 -0.225 0.35" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="1" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_shoulder_pitch_link">
    <!-- intermediate link shoulder pitch -> roll (shoulder axes intersect); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.08 x 0.08 x 0.08 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001280" ixy="0" ixz="0" iyy="0.001280" iyz="0" izz="0.001280"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.07"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="r_shoulder_roll" type="revolute">
    <!-- + moves the hand towards +y (left abduction / right adduction) -->
    <parent link="r_shoulder_pitch_link"/>
    <child link="r_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.8" upper="0.3" effort="60" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_shoulder_roll_link">
    <!-- intermediate link shoulder roll -> yaw; visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.08 x 0.08 x 0.1 m, centred at the COM -->
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.001640" ixy="0" ixz="0" iyy="0.001640" iyz="0" izz="0.001280"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="r_shoulder_yaw" type="revolute">
    <!-- rotation about the upper-arm axis; + turns a bent forearm towards +y -->
    <parent link="r_shoulder_roll_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="45" velocity="4"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_upper_arm">
    <!-- collision cylinder along the upper-arm axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.045 m, l=0.3 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="2.8"/>
      <inertia ixx="0.022417" ixy="0" ixz="0" iyy="0.022417" iyz="0" izz="0.002835"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.2"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="r_upper_arm_cyl">
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow" type="revolute">
    <!-- - bends the elbow (forearm swings forward); 0 = straight arm -->
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0" effort="40" velocity="4.5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_forearm">
    <!-- collision cylinder along the forearm axis, treated as a capsule -->
    <inertial>
      <!-- inertia: uniform solid cylinder r=0.04 m, l=0.26 m, axis z, centred at the COM -->
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.009653" ixy="0" ixz="0" iyy="0.009653" iyz="0" izz="0.001280"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.18"/></geometry>
      <material name="grey"/>
    </visual>
    <collision name="r_forearm_cyl">
      <origin xyz="0 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.18"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_yaw" type="revolute">
    <!-- rotation about the forearm axis (pronation/supination) -->
    <parent link="r_forearm"/>
    <child link="r_wrist_link"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="25" velocity="5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_wrist_link">
    <!-- intermediate link wrist yaw -> wrist pitch (axes intersect); visual only -->
    <inertial>
      <!-- inertia: uniform solid box 0.05 x 0.05 x 0.05 m, centred at the COM -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000208" ixy="0" ixz="0" iyy="0.000208" iyz="0" izz="0.000208"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.045 0.045"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="r_wrist_pitch" type="revolute">
    <!-- - bends the hand forward, + backward -->
    <parent link="r_wrist_link"/>
    <child link="r_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="25" velocity="5"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="r_hand">
    <!-- simple hand; palm faces the body (+y) at the zero pose -->
    <inertial>
      <!-- inertia: uniform solid box 0.09 x 0.04 x 0.14 m, centred at the COM -->
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.001237" ixy="0" ixz="0" iyy="0.001616" iyz="0" izz="0.000566"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision name="r_hand_sph">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_ft_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_wrist_ft"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_wrist_ft">
    <!-- wrist F/T / wrench frame at the wrist axes intersection, aligned with the hand (frame only, no inertial) -->
  </link>
  <joint name="r_grasp_joint" type="fixed">
    <parent link="r_hand"/>
    <child link="r_grasp"/>
    <origin xyz="0 0 -0.08" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="r_grasp">
    <!-- grasp point at the hand centre; z = palm normal (out of the palm, towards the body at zero pose), x forward (frame only, no inertial) -->
  </link>

</robot>
