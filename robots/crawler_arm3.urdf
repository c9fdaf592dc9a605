<?xml version="1.0"?>
<!-- crawler_arm3: the default crawler's box body with a three-joint arm on its front (+x):
     shoulder, elbow and wrist, all pitch servos, and a tip that carries the touch sensor.
     J = 3, T = 1, S = 4. Units: m, kg, rad, N m, rad/s. -->
<robot name="crawler_arm3">
  <material name="body_blue"><color rgba="0.20 0.40 0.80 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <material name="tip_red"><color rgba="0.85 0.10 0.10 1"/></material>
  <material name="hand_yellow"><color rgba="0.95 0.80 0.20 1"/></material>

  <link name="body">
    <!-- solid box 0.30 x 0.20 x 0.06 -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00363" ixy="0" ixz="0" iyy="0.0078" iyz="0" izz="0.0108"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.3 0.2 0.06"/></geometry><material name="body_blue"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.3 0.2 0.06"/></geometry></collision>
    <contact><lateral_friction value="0.1"/></contact>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="body"/>
    <child link="upper_arm"/>
    <!-- front top edge of the body; +angle pitches the arm down -->
    <origin xyz="0.15 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.0" effort="3.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.06 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="1.35e-05" ixy="0" ixz="0" iyy="0.000115" iyz="0" izz="0.000115"/>
    </inertial>
    <visual><origin xyz="0.06 0 0" rpy="0 0 0"/><geometry><box size="0.12 0.03 0.03"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.06 0 0" rpy="0 0 0"/><geometry><box size="0.12 0.03 0.03"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="2.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.07"/>
      <inertia ixx="7.29e-06" ixy="0" ixz="0" iyy="6.2e-05" iyz="0" izz="6.2e-05"/>
    </inertial>
    <visual><origin xyz="0.05 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.025 0.025"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.05 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.025 0.025"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.10 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.5" effort="1.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.035 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="2.67e-06" ixy="0" ixz="0" iyy="1.77e-05" iyz="0" izz="1.77e-05"/>
    </inertial>
    <visual><origin xyz="0.035 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.02 0.02"/></geometry><material name="hand_yellow"/></visual>
    <collision><origin xyz="0.035 0 0" rpy="0 0 0"/><geometry><box size="0.07 0.02 0.02"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="tip_mount" type="fixed">
    <parent link="hand"/>
    <child link="tip"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry><material name="tip_red"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <contact><lateral_friction value="1.5"/></contact>
  </link>

  <gazebo reference="tip">
    <sensor name="tip_touch" type="contact"/>
  </gazebo>
</robot>
