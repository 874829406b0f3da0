<?xml version="1.0"?>
<!-- One driven wheel: a continuous joint turned so the wheel spins about
     the body's y axis (rpy="-1.57 0 0" with axis z, as maker URDFs do). -->
<robot xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:macro name="wheel" params="prefix side reflect">
    <link name="${prefix}wheel_${side}_link">
      <visual>
        <geometry><mesh filename="package://gundamq_bot_description/meshes/wheel.stl"/></geometry>
      </visual>
      <collision>
        <geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry>
      </collision>
      <inertial>
        <mass value="${wheel_mass}"/>
        <inertia ixx="1.1e-5" ixy="0" ixz="0" iyy="1.1e-5" iyz="0" izz="2.0e-5"/>
      </inertial>
    </link>
    <joint name="${prefix}wheel_${side}_joint" type="continuous">
      <parent link="${prefix}base_link"/>
      <child link="${prefix}wheel_${side}_link"/>
      <origin xyz="0 ${reflect * wheel_separation / 2} ${wheel_radius - 0.010}" rpy="-1.57 0 0"/>
      <axis xyz="0 0 1"/>
      <limit effort="1.0" velocity="${max_speed / wheel_radius}"/>
    </joint>
    <transmission name="${prefix}wheel_${side}_transmission">
      <type>transmission_interface/SimpleTransmission</type>
      <joint name="${prefix}wheel_${side}_joint"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
      <actuator name="${prefix}wheel_${side}_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
    </transmission>
  </xacro:macro>
</robot>
