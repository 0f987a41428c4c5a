<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A drinks can (r 3.3 cm, 12 cm tall). -->
<robot name="can_red">
  <material name="red"><color rgba="0.80 0.12 0.10 1"/></material>
  <material name="metal"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.06"/><mass value="0.35"/><inertia ixx="0.000515" ixy="0" ixz="0" iyy="0.000515" iyz="0" izz="0.000191"/></inertial>
    <visual><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.033" length="0.11"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0.115"/><geometry><cylinder radius="0.03036" length="0.01"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0 0 0.06"/><geometry><cylinder radius="0.033" length="0.12"/></geometry></collision>
  </link>
</robot>
