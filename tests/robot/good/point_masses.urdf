<?xml version="1.0"?>
<!-- tests/robot/good: inertias that are not positive definite, as published descriptions write
     them: a 1e-6 placeholder root (KDL's workaround) fixed to the trunk, a foot of zero inertia on
     a fixed joint carrying the touch sensor, and a leg of zero inertia on a moving joint -->
<robot name="point_masses">
  <link name="base">
    <inertial><mass value="1e-06"/><inertia ixx="1e-06" ixy="1e-06" ixz="1e-06" iyy="1e-06" iyz="1e-06" izz="1e-06"/></inertial>
  </link>
  <link name="trunk">
    <inertial><mass value="1.0"/><inertia ixx="0.002" iyy="0.004" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><box size="0.24 0.12 0.06"/></geometry></visual>
    <collision><geometry><box size="0.24 0.12 0.06"/></geometry></collision>
  </link>
  <link name="leg">
    <inertial><origin xyz="0 0 -0.06"/><mass value="0.1"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 -0.06"/><geometry><box size="0.02 0.02 0.12"/></geometry></visual>
    <collision><origin xyz="0 0 -0.06"/><geometry><box size="0.02 0.02 0.12"/></geometry></collision>
  </link>
  <link name="foot">
    <inertial><mass value="0.01"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <joint name="base_fixed" type="fixed"><parent link="base"/><child link="trunk"/></joint>
  <joint name="hip" type="revolute">
    <parent link="trunk"/><child link="leg"/><origin xyz="0.12 0 -0.03"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="5"/>
  </joint>
  <joint name="foot_fixed" type="fixed"><parent link="leg"/><child link="foot"/><origin xyz="0 0 -0.12"/></joint>
  <gazebo reference="foot"><sensor name="foot_contact" type="contact"/></gazebo>
</robot>
