<?xml version="1.0"?>
<!-- Clearpath Husky A200, written for lavender from the published figures:
     990 x 670 x 390 mm, 50 kg, wheel radius 0.165 m, track 0.571 m,
     wheelbase 0.512 m, ground clearance 0.13 m. See README.md for the
     derivation of every number. Collisions are primitives; the visuals are
     the project's own coarse meshes (make_meshes.py). -->
<robot name="husky">
  <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
  <material name="dark_grey"><color rgba="0.16 0.16 0.16 1"/></material>
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>

  <!-- On the ground under the robot's centre: the pose the simulator reports. -->
  <link name="base_footprint"/>

  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.165" rpy="0 0 0"/>
  </joint>

  <!-- Chassis, origin at axle height. 39.6 kg = 50 kg less four 2.6 kg wheels;
       inertia of a uniform 0.99 x 0.57 x 0.26 m box. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="39.6"/>
      <inertia ixx="1.2953" ixy="0" ixz="0" iyy="3.4574" iyz="0" izz="4.3065"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/chassis.ply"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><box size="0.99 0.57 0.26"/></geometry>
    </collision>
  </link>

  <!-- Wheels: 2.6 kg solid cylinders r = 0.165, w = 0.11, axis along y.
       Centres at x = +-wheelbase/2 = +-0.256, y = +-track/2 = +-0.2855. -->
  <link name="front_left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.02032" ixy="0" ixz="0" iyy="0.02032" iyz="0" izz="0.03539"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/wheel.ply"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.165" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="front_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="front_left_wheel_link"/>
    <origin xyz="0.256 0.2855 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="front_right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.02032" ixy="0" ixz="0" iyy="0.02032" iyz="0" izz="0.03539"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/wheel.ply"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.165" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="front_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="front_right_wheel_link"/>
    <origin xyz="0.256 -0.2855 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="rear_left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.02032" ixy="0" ixz="0" iyy="0.02032" iyz="0" izz="0.03539"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/wheel.ply"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.165" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel_link"/>
    <origin xyz="-0.256 0.2855 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="rear_right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.02032" ixy="0" ixz="0" iyy="0.02032" iyz="0" izz="0.03539"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/wheel.ply"/></geometry>
      <material name="dark_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.165" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel_link"/>
    <origin xyz="-0.256 -0.2855 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <!-- RealSense D435 on a mast at the front, 0.55 m above the ground, pitched
       15 degrees down so the near rows fill the lower part of the image. The
       renderer's default camera.mount is this pose (tests/sim/mount_test.cc). -->
  <link name="camera_mast_link">
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.16"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="camera_mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_mast_link"/>
    <origin xyz="0.40 0 0.225" rpy="0 0 0"/>
  </joint>

  <link name="camera_link">
    <visual>
      <geometry><mesh filename="meshes/camera.ply"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.40 0 0.385" rpy="0 0.2617994 0"/>
  </joint>

  <!-- Optical frame (z forward, x right, y down), as the RealSense driver names it. -->
  <link name="camera_color_optical_frame"/>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_color_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963 0 -1.5707963"/>
  </joint>
</robot>
