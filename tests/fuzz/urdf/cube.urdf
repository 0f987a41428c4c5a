<?xml version="1.0"?>
<robot name="cube">
  <material name="red"><color rgba="0.85 0.20 0.20 1"/></material>
  <link name="body">
    <inertial><mass value="0.1"/><inertia ixx="0.0000417" ixy="0" ixz="0" iyy="0.0000417" iyz="0" izz="0.0000417"/></inertial>
    <visual><geometry><box size="0.05 0.05 0.05"/></geometry><material name="red"/></visual>
    <collision><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
  </link>
</robot>
