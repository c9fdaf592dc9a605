<?xml version="1.0"?>
<!-- tests/robot/bad: a robot without links (xacro output of a file whose macros were never called) -->
<robot name="empty_robot">
</robot>
