<?xml version="1.0"?>
<!-- crawler_mesh: the default crawler's layout drawn and collided with meshes (robots/meshes/,
     made by make_meshes.py): a bevelled octagonal body (OBJ), tapered hexagonal arm links
     (binary STL; ASCII STL in millimetres, scaled) and an icosphere tip (OBJ) with the touch
     sensor. Collisions are the meshes' convex hulls; inertia comes from <inertial>.
     J = 2, T = 1, S = 3. Units: m, kg, rad, N m, rad/s. -->
<robot name="crawler_mesh">
  <material name="body_blue"><color rgba="0.20 0.40 0.80 1"/></material>
  <material name="arm_orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <material name="tip_red"><color rgba="0.85 0.10 0.10 1"/></material>

  <link name="body">
    <!-- about a solid box 0.28 x 0.20 x 0.06 -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00363" ixy="0" ixz="0" iyy="0.00683" iyz="0" izz="0.00987"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body.obj"/></geometry><material name="body_blue"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/body.obj"/></geometry></collision>
    <contact><lateral_friction value="0.1"/></contact>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="body"/>
    <child link="upper_arm"/>
    <!-- front top edge of the body; +angle pitches the arm down -->
    <origin xyz="0.14 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.0" effort="3.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.07 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.5e-05" ixy="0" ixz="0" iyy="0.000171" iyz="0" izz="0.000171"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/upper_arm.stl"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/upper_arm.stl"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="2.0" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="forearm">
    <!-- forearm.stl is in millimetres -->
    <inertial>
      <origin xyz="0.06 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="8.33e-06" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/forearm.stl" scale="0.001 0.001 0.001"/></geometry><material name="arm_orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/forearm.stl" scale="0.001 0.001 0.001"/></geometry></collision>
    <contact><lateral_friction value="0.5"/></contact>
  </link>
  <joint name="tip_mount" type="fixed">
    <parent link="forearm"/>
    <child link="tip"/>
    <origin xyz="0.12 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.05e-06" ixy="0" ixz="0" iyy="2.05e-06" iyz="0" izz="2.05e-06"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/tip.obj"/></geometry><material name="tip_red"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/tip.obj"/></geometry></collision>
    <contact><lateral_friction value="1.5"/></contact>
  </link>

  <gazebo reference="tip">
    <sensor name="tip_touch" type="contact"/>
  </gazebo>
</robot>
