<?xml version="1.0"?>
<!-- A Kobuki-sized differential-drive base, written for gundamq (not Yujin's
     file): wheel radius 0.035 m, wheel separation 0.230 m, 0.70 m/s and
     pi rad/s; a round 0.352 m body. -->
<robot name="kobuki_sized">
  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.0102" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="0.001 0 0.05199" rpy="0 0 0"/>
      <geometry><cylinder length="0.10938" radius="0.176"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0 0.05949" rpy="0 0 0"/>
      <geometry><cylinder length="0.10938" radius="0.176"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.019995" ixy="0" ixz="0" iyy="0.019995" iyz="0" izz="0.03675"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0.00 0.115 0.0250" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_left_link">
    <collision>
      <geometry><cylinder length="0.0206" radius="0.035"/></geometry>
    </collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0.00 -0.115 0.0250" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_right_link">
    <collision>
      <geometry><cylinder length="0.0206" radius="0.035"/></geometry>
    </collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>

  <gundamq>
    <limit name="linear.x.max_velocity" value="0.70"/>
    <limit name="angular.z.max_velocity" value="3.14159265"/>
    <limit name="linear.x.max_acceleration" value="1.0"/>
    <limit name="angular.z.max_acceleration" value="3.0"/>
  </gundamq>
</robot>
