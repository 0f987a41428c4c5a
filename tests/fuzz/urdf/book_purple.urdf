<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A paperback lying flat (16 x 23 x 3.5 cm). -->
<robot name="book_purple">
  <material name="purple"><color rgba="0.50 0.20 0.65 1"/></material>
  <material name="paper"><color rgba="0.96 0.95 0.90 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.0175"/><mass value="0.5"/><inertia ixx="0.00226" ixy="0" ixz="0" iyy="0.00112" iyz="0" izz="0.00327"/></inertial>
    <visual><origin xyz="0 0 0.002"/><geometry><box size="0.16 0.23 0.004"/></geometry><material name="purple"/></visual>
    <visual><origin xyz="0 0 0.033"/><geometry><box size="0.16 0.23 0.004"/></geometry><material name="purple"/></visual>
    <visual><origin xyz="-0.078 0 0.0175"/><geometry><box size="0.004 0.23 0.035"/></geometry><material name="purple"/></visual>
    <visual><origin xyz="0.001 0 0.0175"/><geometry><box size="0.15 0.222 0.027"/></geometry><material name="paper"/></visual>
    <collision><origin xyz="0 0 0.0175"/><geometry><box size="0.16 0.23 0.035"/></geometry></collision>
  </link>
</robot>
