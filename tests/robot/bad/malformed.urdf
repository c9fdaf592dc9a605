<?xml version="1.0"?>
<!-- tests/robot/bad: malformed XML (the link is never closed) -->
<robot name="bad">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
</robot>
