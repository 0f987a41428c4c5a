<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. Three toy blocks (5 cm) stacked, each its own link. -->
<robot name="block_stack">
  <material name="red"><color rgba="0.80 0.12 0.10 1"/></material>
  <material name="green"><color rgba="0.15 0.60 0.20 1"/></material>
  <material name="blue"><color rgba="0.15 0.30 0.80 1"/></material>
  <link name="block_0">
    <inertial><origin xyz="0 0 0.025"/><mass value="0.06"/><inertia ixx="2.5e-05" ixy="0" ixz="0" iyy="2.5e-05" iyz="0" izz="2.5e-05"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.05 0.05 0.05"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
  </link>
  <link name="block_1">
    <inertial><origin xyz="0 0 0.025"/><mass value="0.06"/><inertia ixx="2.5e-05" ixy="0" ixz="0" iyy="2.5e-05" iyz="0" izz="2.5e-05"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.05 0.05 0.05"/></geometry><material name="green"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
  </link>
  <link name="block_2">
    <inertial><origin xyz="0 0 0.025"/><mass value="0.06"/><inertia ixx="2.5e-05" ixy="0" ixz="0" iyy="2.5e-05" iyz="0" izz="2.5e-05"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.05 0.05 0.05"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.05 0.05 0.05"/></geometry></collision>
  </link>
  <joint name="block_1_joint" type="fixed"><parent link="block_0"/><child link="block_1"/><origin xyz="0.004 0.003 0.05" rpy="0 0 0.35"/></joint>
  <joint name="block_2_joint" type="fixed"><parent link="block_1"/><child link="block_2"/><origin xyz="-0.004 0.003 0.05" rpy="0 0 0.7"/></joint>
</robot>
