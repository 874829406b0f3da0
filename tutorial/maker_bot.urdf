<?xml version="1.0" ?>
<!-- A maker-style description as such files come: the xacro it was expanded from
     left in comments, meshes from a package this clone does not have, a lidar and a
     camera link, Gazebo plugins, a transmission. gundamq reads what it needs and
     ignores the rest. -->
<!-- <xacro:include filename="$(find maker_bot_description)/urdf/common.xacro"/> -->
<robot name="maker_bot" xmlns:xacro="http://ros.org/wiki/xacro">
  <!-- <xacro:property name="wheel_radius" value="0.05"/> -->
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <visual><geometry><mesh filename="package://maker_bot_description/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <collision><origin xyz="-0.05 0 0.06" rpy="0 0 0"/><geometry><box size="0.40 0.32 0.12"/></geometry></collision>
    <inertial><mass value="6.0"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.12"/></inertial>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.18 0" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit effort="5" velocity="16.0"/>
  </joint>
  <link name="left_wheel">
    <visual><geometry><mesh filename="package://maker_bot_description/meshes/wheel.dae"/></geometry></visual>
    <collision><geometry><cylinder length="0.03" radius="0.05"/></geometry></collision>
    <inertial><mass value="0.3"/><inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.18 0" rpy="-1.5707963 0 0"/><axis xyz="0 0 1"/>
    <limit effort="5" velocity="16.0"/>
  </joint>
  <link name="right_wheel">
    <visual><geometry><mesh filename="package://maker_bot_description/meshes/wheel.dae"/></geometry></visual>
    <collision><geometry><cylinder length="0.03" radius="0.05"/></geometry></collision>
    <inertial><mass value="0.3"/><inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0004"/></inertial>
  </link>

  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/><child link="caster"/><origin xyz="-0.2 0 -0.03" rpy="0 0 0"/>
  </joint>
  <link name="caster">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
    <inertial><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial>
  </link>

  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/><child link="laser"/><origin xyz="0.1 0 0.16" rpy="0 0 0"/>
  </joint>
  <link name="laser">
    <visual><geometry><mesh filename="package://maker_bot_description/meshes/lidar.stl"/></geometry></visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/><child link="camera_link"/><origin xyz="0.15 0 0.14" rpy="0 0 0"/>
  </joint>
  <link name="camera_link"/>

  <transmission name="left_wheel_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_wheel_joint"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
  </transmission>
  <gazebo reference="laser">
    <sensor type="ray" name="laser_sensor">
      <update_rate>10</update_rate>
      <ray>
        <scan><horizontal><samples>360</samples><min_angle>-3.14159</min_angle><max_angle>3.14159</max_angle></horizontal></scan>
        <range><min>0.12</min><max>8.0</max></range>
      </ray>
    </sensor>
  </gazebo>
  <gazebo>
    <plugin name="diff_drive" filename="libgazebo_ros_diff_drive.so"><wheel_separation>0.36</wheel_separation></plugin>
  </gazebo>
</robot>
