<?xml version="1.0"?>
<robot name="can">
  <material name="blue"><color rgba="0.20 0.35 0.85 1"/></material>
  <link name="body">
    <inertial><mass value="0.12"/><inertia ixx="0.00011" ixy="0" ixz="0" iyy="0.00011" iyz="0" izz="0.000054"/></inertial>
    <visual><geometry><cylinder radius="0.03" length="0.1"/></geometry><material name="blue"/></visual>
    <collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>
  </link>
</robot>
