<?xml version="1.0"?>
<!-- tests/robot/bad: an inertia that is no number (one that is merely not positive definite is a
     point mass: tests/robot/good/point_masses.urdf) -->
<robot name="bad">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" iyy="inf" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial><collision><geometry><box size="0.2 0.1 0.05"/></geometry></collision></link>
  <link name="arm"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial><collision><geometry><box size="0.1 0.02 0.02"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="2" velocity="3"/></joint>
</robot>
