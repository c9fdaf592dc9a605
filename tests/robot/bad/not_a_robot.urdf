<?xml version="1.0"?>
<!-- tests/robot/bad: well-formed XML that is not a URDF -->
<sdf version="1.6"><model name="m"/></sdf>
