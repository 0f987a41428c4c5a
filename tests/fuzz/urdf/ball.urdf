<?xml version="1.0"?>
<robot name="ball">
  <material name="yellow"><color rgba="0.95 0.80 0.15 1"/></material>
  <link name="body">
    <inertial><mass value="0.06"/><inertia ixx="0.0000216" ixy="0" ixz="0" iyy="0.0000216" iyz="0" izz="0.0000216"/></inertial>
    <visual><geometry><sphere radius="0.03"/></geometry><material name="yellow"/></visual>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
