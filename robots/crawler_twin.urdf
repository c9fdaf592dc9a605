<?xml version="1.0"?>
<!-- crawler_twin: a wide box body with two arms, one on its left (+y) side and one on its right
     (-y), both reaching forward (+x), each with a shoulder and an elbow pitch servo and a tip
     carrying a touch sensor. J = 4, T = 2, S = 6. Units: m, kg, rad, N m, rad/s. -->
<robot name="crawler_twin">
  <material name="body_blue"><color rgba="0.20 0.40 0.80 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <material name="tip_red"><color rgba="0.85 0.10 0.10 1"/></material>

  <link name="body">
    <!-- solid box 0.26 x 0.20 x 0.06 -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00436" ixy="0" ixz="0" iyy="0.00712" iyz="0" izz="0.0108"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.26 0.2 0.06"/></geometry><material name="body_blue"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.26 0.2 0.06"/></geometry></collision>
    <contact><lateral_friction value="0.1"/></contact>
  </link>
  <joint name="left_shoulder" type="revolute">
    <parent link="body"/>
    <child link="left_upper_arm"/>
    <!-- left side, near the front, top; +angle pitches the arm down -->
    <origin xyz="0.10 0.115 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.0" effort="3.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="0.065 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="9.38e-06" ixy="0" ixz="0" iyy="0.000131" iyz="0" izz="0.000131"/>
    </inertial>
    <visual><origin xyz="0.065 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.025 0.025"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.065 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.025 0.025"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="0.13 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="2.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="left_forearm">
    <inertial>
      <origin xyz="0.06 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="4.67e-06" ixy="0" ixz="0" iyy="8.63e-05" iyz="0" izz="8.63e-05"/>
    </inertial>
    <visual><origin xyz="0.06 0 0" rpy="0 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.06 0 0" rpy="0 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="left_tip_mount" type="fixed">
    <parent link="left_forearm"/>
    <child link="left_tip"/>
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
  </joint>
  <link name="left_tip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry><material name="tip_red"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <contact><lateral_friction value="1.5"/></contact>
  </link>
  <joint name="right_shoulder" type="revolute">
    <parent link="body"/>
    <child link="right_upper_arm"/>
    <!-- right side, near the front, top; +angle pitches the arm down -->
    <origin xyz="0.10 -0.115 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.0" effort="3.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="0.065 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="9.38e-06" ixy="0" ixz="0" iyy="0.000131" iyz="0" izz="0.000131"/>
    </inertial>
    <visual><origin xyz="0.065 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.025 0.025"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.065 0 0" rpy="0 0 0"/><geometry><box size="0.13 0.025 0.025"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="0.13 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="2.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="right_forearm">
    <inertial>
      <origin xyz="0.06 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="4.67e-06" ixy="0" ixz="0" iyy="8.63e-05" iyz="0" izz="8.63e-05"/>
    </inertial>
    <visual><origin xyz="0.06 0 0" rpy="0 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.06 0 0" rpy="0 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="right_tip_mount" type="fixed">
    <parent link="right_forearm"/>
    <child link="right_tip"/>
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
  </joint>
  <link name="right_tip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry><material name="tip_red"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <contact><lateral_friction value="1.5"/></contact>
  </link>

  <gazebo reference="left_tip">
    <sensor name="left_touch" type="contact"/>
  </gazebo>
  <gazebo reference="right_tip">
    <sensor name="right_touch" type="contact"/>
  </gazebo>
</robot>
