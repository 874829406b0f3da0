<?xml version="1.0"?>
<!-- A TurtleBot3-Burger-sized robot as xacro: properties, a macro used for
     both wheels, math in ${}, an $(arg) with a default and an include found
     with $(find). Expand it with xacrodoc:
       xacrodoc gundamq_bot.urdf.xacro -d robots namespace:=tb3_
     gundamq does that itself when it reads this file. -->
<robot name="gundamq_bot" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:arg name="namespace" default=""/>
  <xacro:property name="prefix" value="$(arg namespace)"/>
  <xacro:property name="wheel_radius" value="0.033"/>
  <xacro:property name="wheel_width" value="0.018"/>
  <xacro:property name="wheel_mass" value="0.0285"/>
  <xacro:property name="wheel_separation" value="${2 * 0.080}"/>
  <xacro:property name="max_speed" value="0.22"/>
  <xacro:property name="base_size" value="0.140"/>

  <xacro:include filename="$(find gundamq_bot_description)/urdf/wheel.xacro"/>

  <link name="${prefix}base_footprint"/>
  <joint name="${prefix}base_joint" type="fixed">
    <parent link="${prefix}base_footprint"/>
    <child link="${prefix}base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <link name="${prefix}base_link">
    <visual>
      <origin xyz="-0.032 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://gundamq_bot_description/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <geometry><box size="${base_size} ${base_size} ${base_size}"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.825"/>
      <inertia ixx="2.2e-3" ixy="0" ixz="0" iyy="2.1e-3" iyz="0" izz="2.0e-3"/>
    </inertial>
  </link>

  <xacro:wheel prefix="${prefix}" side="left" reflect="1"/>
  <xacro:wheel prefix="${prefix}" side="right" reflect="-1"/>

  <joint name="${prefix}caster_back_joint" type="fixed">
    <parent link="${prefix}base_link"/>
    <child link="${prefix}caster_back_link"/>
    <origin xyz="-0.081 0 -0.004" rpy="-1.57 0 0"/>
  </joint>
  <link name="${prefix}caster_back_link">
    <collision>
      <origin xyz="0 0.001 0" rpy="0 0 0"/>
      <geometry><box size="0.030 0.009 0.020"/></geometry>
    </collision>
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <gazebo reference="${prefix}base_link"><material>Gazebo/DarkGrey</material></gazebo>
</robot>
