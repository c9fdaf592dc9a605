<?xml version="1.0"?>
<!-- The default crawler (paper, section 4.1): a box body sliding on the ground and, on its front
     (+x), an arm of two pitch servos ending in a tip that carries the touch sensor. The arm is a
     leg: the shoulder (at the body's top front edge) lifts and lowers it, the upper arm reaches
     forward level, the forearm hangs down from the elbow, and the elbow swings the tip forward
     and back. The natural gait is the paper's cycle: reach (swing the tip forward in the air),
     touch (lower it onto the ground), pull (swing it back on the ground: high friction at the
     tip, low under the body, so the body slides forward), lift. The joint limits bound each
     motion to its useful range, so a gait made of extreme targets (and of touch events) is a
     good one, and the truncated-normal noise of a policy changes it little.
     Units: m, kg, rad, N m, rad/s. -->
<robot name="crawler">
  <material name="body_blue"><color rgba="0.20 0.40 0.80 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <material name="tip_red"><color rgba="0.85 0.10 0.10 1"/></material>

  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.0"/>
      <!-- solid box 0.30 x 0.20 x 0.10 -->
      <inertia ixx="0.004167" ixy="0" ixz="0" iyy="0.008333" iyz="0" izz="0.010833"/>
    </inertial>
    <visual><geometry><box size="0.30 0.20 0.10"/></geometry><material name="body_blue"/></visual>
    <collision><geometry><box size="0.30 0.20 0.10"/></geometry></collision>
    <contact><lateral_friction value="0.1"/></contact>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="body"/>
    <child link="upper_arm"/>
    <!-- front top edge of the body; +angle pitches the arm down (presses the tip on the ground) -->
    <origin xyz="0.15 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="0.2" effort="3.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.07 0 0"/>
      <mass value="0.10"/>
      <inertia ixx="0.000015" ixy="0" ixz="0" iyy="0.000171" iyz="0" izz="0.000171"/>
    </inertial>
    <visual><origin xyz="0.07 0 0"/><geometry><box size="0.14 0.03 0.03"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.07 0 0"/><geometry><box size="0.14 0.03 0.03"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <!-- end of the upper arm; the forearm's x axis points down (pitch pi/2): at 0 the forearm
         hangs vertically, +angle swings the tip back (the pull), -angle forward (the reach) -->
    <origin xyz="0.14 0 0" rpy="0 1.5708 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.9" upper="0.9" effort="2.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="0.04 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000047" iyz="0" izz="0.000047"/>
    </inertial>
    <visual><origin xyz="0.04 0 0"/><geometry><box size="0.08 0.025 0.025"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0.04 0 0"/><geometry><box size="0.08 0.025 0.025"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>

  <joint name="tip_mount" type="fixed">
    <parent link="forearm"/>
    <child link="tip"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="0.0000018" ixy="0" ixz="0" iyy="0.0000018" iyz="0" izz="0.0000018"/>
    </inertial>
    <visual><geometry><sphere radius="0.015"/></geometry><material name="tip_red"/></visual>
    <collision><geometry><sphere radius="0.015"/></geometry></collision>
    <contact><lateral_friction value="1.5"/></contact>
  </link>

  <gazebo reference="tip">
    <sensor name="tip_touch" type="contact"/>
  </gazebo>
</robot>
