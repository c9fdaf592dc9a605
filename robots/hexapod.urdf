<?xml version="1.0"?>
<!-- hexapod: a long box body on six legs (front/middle/rear, left/right), each a hip pitch and a knee pitch servo; a touch sensor in each foot. J = 12, T = 6, S = 18. Units: m, kg, rad, N m, rad/s. -->
<robot name="hexapod">
  <material name="body_green"><color rgba="0.25 0.60 0.35 1"/></material>
  <material name="leg_grey"><color rgba="0.70 0.70 0.72 1"/></material>
  <material name="foot_red"><color rgba="0.85 0.10 0.10 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0"/><mass value="1.2"/><inertia ixx="0.00221" ixy="0" ixz="0" iyy="0.0132" iyz="0" izz="0.0149"/></inertial>
    <visual><geometry><box size="0.36 0.14 0.05"/></geometry><material name="body_green"/></visual>
    <collision><geometry><box size="0.36 0.14 0.05"/></geometry></collision>
    <contact><lateral_friction value="0.1"/></contact>
  </link>
  <joint name="front_left_hip" type="revolute">
    <parent link="body"/><child link="front_left_thigh"/>
    <origin xyz="0.13 0.085 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3.0" velocity="4.0"/>
  </joint>
  <link name="front_left_thigh">
    <inertial><origin xyz="0 0 -0.035"/><mass value="0.06"/><inertia ixx="2.6e-05" ixy="0" ixz="0" iyy="2.6e-05" iyz="0" izz="3e-06"/></inertial>
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="front_left_knee" type="revolute">
    <parent link="front_left_thigh"/><child link="front_left_shin"/>
    <origin xyz="0 0 -0.07"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="2.0" velocity="4.0"/>
  </joint>
  <link name="front_left_shin">
    <inertial><origin xyz="0 0 -0.04"/><mass value="0.05"/><inertia ixx="2.75e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="front_left_foot_mount" type="fixed">
    <parent link="front_left_shin"/><child link="front_left_foot"/>
    <origin xyz="0 0 -0.08"/>
  </joint>
  <link name="front_left_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="6e-07" ixy="0" ixz="0" iyy="6e-07" iyz="0" izz="6e-07"/></inertial>
    <visual><geometry><sphere radius="0.012"/></geometry><material name="foot_red"/></visual>
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1.2"/></contact>
  </link>
  <joint name="front_right_hip" type="revolute">
    <parent link="body"/><child link="front_right_thigh"/>
    <origin xyz="0.13 -0.085 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3.0" velocity="4.0"/>
  </joint>
  <link name="front_right_thigh">
    <inertial><origin xyz="0 0 -0.035"/><mass value="0.06"/><inertia ixx="2.6e-05" ixy="0" ixz="0" iyy="2.6e-05" iyz="0" izz="3e-06"/></inertial>
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="front_right_knee" type="revolute">
    <parent link="front_right_thigh"/><child link="front_right_shin"/>
    <origin xyz="0 0 -0.07"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="2.0" velocity="4.0"/>
  </joint>
  <link name="front_right_shin">
    <inertial><origin xyz="0 0 -0.04"/><mass value="0.05"/><inertia ixx="2.75e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="front_right_foot_mount" type="fixed">
    <parent link="front_right_shin"/><child link="front_right_foot"/>
    <origin xyz="0 0 -0.08"/>
  </joint>
  <link name="front_right_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="6e-07" ixy="0" ixz="0" iyy="6e-07" iyz="0" izz="6e-07"/></inertial>
    <visual><geometry><sphere radius="0.012"/></geometry><material name="foot_red"/></visual>
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1.2"/></contact>
  </link>
  <joint name="middle_left_hip" type="revolute">
    <parent link="body"/><child link="middle_left_thigh"/>
    <origin xyz="0.0 0.085 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3.0" velocity="4.0"/>
  </joint>
  <link name="middle_left_thigh">
    <inertial><origin xyz="0 0 -0.035"/><mass value="0.06"/><inertia ixx="2.6e-05" ixy="0" ixz="0" iyy="2.6e-05" iyz="0" izz="3e-06"/></inertial>
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="middle_left_knee" type="revolute">
    <parent link="middle_left_thigh"/><child link="middle_left_shin"/>
    <origin xyz="0 0 -0.07"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="2.0" velocity="4.0"/>
  </joint>
  <link name="middle_left_shin">
    <inertial><origin xyz="0 0 -0.04"/><mass value="0.05"/><inertia ixx="2.75e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="middle_left_foot_mount" type="fixed">
    <parent link="middle_left_shin"/><child link="middle_left_foot"/>
    <origin xyz="0 0 -0.08"/>
  </joint>
  <link name="middle_left_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="6e-07" ixy="0" ixz="0" iyy="6e-07" iyz="0" izz="6e-07"/></inertial>
    <visual><geometry><sphere radius="0.012"/></geometry><material name="foot_red"/></visual>
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1.2"/></contact>
  </link>
  <joint name="middle_right_hip" type="revolute">
    <parent link="body"/><child link="middle_right_thigh"/>
    <origin xyz="0.0 -0.085 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3.0" velocity="4.0"/>
  </joint>
  <link name="middle_right_thigh">
    <inertial><origin xyz="0 0 -0.035"/><mass value="0.06"/><inertia ixx="2.6e-05" ixy="0" ixz="0" iyy="2.6e-05" iyz="0" izz="3e-06"/></inertial>
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="middle_right_knee" type="revolute">
    <parent link="middle_right_thigh"/><child link="middle_right_shin"/>
    <origin xyz="0 0 -0.07"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="2.0" velocity="4.0"/>
  </joint>
  <link name="middle_right_shin">
    <inertial><origin xyz="0 0 -0.04"/><mass value="0.05"/><inertia ixx="2.75e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="middle_right_foot_mount" type="fixed">
    <parent link="middle_right_shin"/><child link="middle_right_foot"/>
    <origin xyz="0 0 -0.08"/>
  </joint>
  <link name="middle_right_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="6e-07" ixy="0" ixz="0" iyy="6e-07" iyz="0" izz="6e-07"/></inertial>
    <visual><geometry><sphere radius="0.012"/></geometry><material name="foot_red"/></visual>
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1.2"/></contact>
  </link>
  <joint name="rear_left_hip" type="revolute">
    <parent link="body"/><child link="rear_left_thigh"/>
    <origin xyz="-0.13 0.085 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3.0" velocity="4.0"/>
  </joint>
  <link name="rear_left_thigh">
    <inertial><origin xyz="0 0 -0.035"/><mass value="0.06"/><inertia ixx="2.6e-05" ixy="0" ixz="0" iyy="2.6e-05" iyz="0" izz="3e-06"/></inertial>
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="rear_left_knee" type="revolute">
    <parent link="rear_left_thigh"/><child link="rear_left_shin"/>
    <origin xyz="0 0 -0.07"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="2.0" velocity="4.0"/>
  </joint>
  <link name="rear_left_shin">
    <inertial><origin xyz="0 0 -0.04"/><mass value="0.05"/><inertia ixx="2.75e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="rear_left_foot_mount" type="fixed">
    <parent link="rear_left_shin"/><child link="rear_left_foot"/>
    <origin xyz="0 0 -0.08"/>
  </joint>
  <link name="rear_left_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="6e-07" ixy="0" ixz="0" iyy="6e-07" iyz="0" izz="6e-07"/></inertial>
    <visual><geometry><sphere radius="0.012"/></geometry><material name="foot_red"/></visual>
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1.2"/></contact>
  </link>
  <joint name="rear_right_hip" type="revolute">
    <parent link="body"/><child link="rear_right_thigh"/>
    <origin xyz="-0.13 -0.085 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="3.0" velocity="4.0"/>
  </joint>
  <link name="rear_right_thigh">
    <inertial><origin xyz="0 0 -0.035"/><mass value="0.06"/><inertia ixx="2.6e-05" ixy="0" ixz="0" iyy="2.6e-05" iyz="0" izz="3e-06"/></inertial>
    <visual><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.035"/><geometry><cylinder radius="0.01" length="0.07"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="rear_right_knee" type="revolute">
    <parent link="rear_right_thigh"/><child link="rear_right_shin"/>
    <origin xyz="0 0 -0.07"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="2.0" velocity="4.0"/>
  </joint>
  <link name="rear_right_shin">
    <inertial><origin xyz="0 0 -0.04"/><mass value="0.05"/><inertia ixx="2.75e-05" ixy="0" ixz="0" iyy="2.75e-05" iyz="0" izz="1.6e-06"/></inertial>
    <visual><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg_grey"/></visual>
    <collision><origin xyz="0 0 -0.04"/><geometry><cylinder radius="0.008" length="0.08"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="rear_right_foot_mount" type="fixed">
    <parent link="rear_right_shin"/><child link="rear_right_foot"/>
    <origin xyz="0 0 -0.08"/>
  </joint>
  <link name="rear_right_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.01"/><inertia ixx="6e-07" ixy="0" ixz="0" iyy="6e-07" iyz="0" izz="6e-07"/></inertial>
    <visual><geometry><sphere radius="0.012"/></geometry><material name="foot_red"/></visual>
    <collision><geometry><sphere radius="0.012"/></geometry></collision>
    <contact><lateral_friction value="1.2"/></contact>
  </link>
  <gazebo reference="front_left_foot">
    <sensor name="front_left_touch" type="contact"/>
  </gazebo>
  <gazebo reference="front_right_foot">
    <sensor name="front_right_touch" type="contact"/>
  </gazebo>
  <gazebo reference="middle_left_foot">
    <sensor name="middle_left_touch" type="contact"/>
  </gazebo>
  <gazebo reference="middle_right_foot">
    <sensor name="middle_right_touch" type="contact"/>
  </gazebo>
  <gazebo reference="rear_left_foot">
    <sensor name="rear_left_touch" type="contact"/>
  </gazebo>
  <gazebo reference="rear_right_foot">
    <sensor name="rear_right_touch" type="contact"/>
  </gazebo>
</robot>
