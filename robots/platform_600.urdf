<?xml version="1.0"?>
<!-- A 0.6 m-wide four-wheeled skid-steer platform, written for gundamq:
     0.8 m x 0.6 m body, wheels of radius 0.10 m at y = +/-0.25 m (two per
     side). URDF 1.2 for the joint limits' acceleration attribute. Its base
     limits come from the wheel joints' <limit>: 10 rad/s and
     10 rad/s^2 give 1.0 m/s, 4.0 rad/s, 1.0 m/s^2, 4.0 rad/s^2. -->
<robot name="platform_600" version="1.2">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.20" rpy="0 0 0"/>
      <geometry><box size="0.80 0.60 0.25"/></geometry>
    </collision>
    <inertial>
      <mass value="40.0"/>
      <inertia ixx="1.4" ixy="0" ixz="0" iyy="2.3" iyz="0" izz="3.3"/>
    </inertial>
  </link>

  <joint name="front_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="front_left_wheel_link"/>
    <origin xyz="0.25 0.25 0.10" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="10" acceleration="10"/>
  </joint>
  <link name="front_left_wheel_link">
    <collision><geometry><cylinder length="0.08" radius="0.10"/></geometry></collision>
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0075"/></inertial>
  </link>

  <joint name="rear_left_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="rear_left_wheel_link"/>
    <origin xyz="-0.25 0.25 0.10" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="10" acceleration="10"/>
  </joint>
  <link name="rear_left_wheel_link">
    <collision><geometry><cylinder length="0.08" radius="0.10"/></geometry></collision>
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0075"/></inertial>
  </link>

  <joint name="front_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="front_right_wheel_link"/>
    <origin xyz="0.25 -0.25 0.10" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="10" acceleration="10"/>
  </joint>
  <link name="front_right_wheel_link">
    <collision><geometry><cylinder length="0.08" radius="0.10"/></geometry></collision>
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0075"/></inertial>
  </link>

  <joint name="rear_right_wheel" type="continuous">
    <parent link="base_link"/>
    <child link="rear_right_wheel_link"/>
    <origin xyz="-0.25 -0.25 0.10" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="10" acceleration="10"/>
  </joint>
  <link name="rear_right_wheel_link">
    <collision><geometry><cylinder length="0.08" radius="0.10"/></geometry></collision>
    <inertial><mass value="1.5"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0075"/></inertial>
  </link>
</robot>
