<?xml version="1.0"?>
<!-- crawler_cylinder: a round, flat body (a puck, cylinder r 0.13 m, 0.05 m high) and a
     longer two-link arm of cylinders (0.18 m and 0.16 m, lying along +x) on its front, ending
     in a tip with the touch sensor. J = 2, T = 1, S = 3. Units: m, kg, rad, N m, rad/s. -->
<robot name="crawler_cylinder">
  <material name="body_blue"><color rgba="0.20 0.40 0.80 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <material name="tip_red"><color rgba="0.85 0.10 0.10 1"/></material>

  <link name="body">
    <!-- solid cylinder r 0.13, h 0.05, axis z -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00532" ixy="0" ixz="0" iyy="0.00532" iyz="0" izz="0.0101"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.13" length="0.05"/></geometry><material name="body_blue"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.13" length="0.05"/></geometry></collision>
    <contact><lateral_friction value="0.1"/></contact>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="body"/>
    <child link="upper_arm"/>
    <!-- front rim, top; +angle pitches the arm down -->
    <origin xyz="0.13 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.1" effort="4.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="upper_arm">
    <!-- cylinder r 0.012, 0.18 long, along x -->
    <inertial>
      <origin xyz="0.09 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="8.64e-06" ixy="0" ixz="0" iyy="0.000328" iyz="0" izz="0.000328"/>
    </inertial>
    <visual><origin xyz="0.09 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.012" length="0.18"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.09 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.012" length="0.18"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.4" effort="3.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="forearm">
    <!-- cylinder r 0.010, 0.16 long, along x -->
    <inertial>
      <origin xyz="0.08 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="0.000173" iyz="0" izz="0.000173"/>
    </inertial>
    <visual><origin xyz="0.08 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.01" length="0.16"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.08 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.01" length="0.16"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="tip_mount" type="fixed">
    <parent link="forearm"/>
    <child link="tip"/>
    <origin xyz="0.16 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="2.56e-06" ixy="0" ixz="0" iyy="2.56e-06" iyz="0" izz="2.56e-06"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.016"/></geometry><material name="tip_red"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.016"/></geometry></collision>
    <contact><lateral_friction value="1.5"/></contact>
  </link>

  <gazebo reference="tip">
    <sensor name="tip_touch" type="contact"/>
  </gazebo>
</robot>
