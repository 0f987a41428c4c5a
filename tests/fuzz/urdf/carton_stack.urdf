<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A stack of 3 cartons, one wide (16 x 22 x 36 cm, 6 kg); each carton its own link. -->
<robot name="carton_stack">
  <material name="cardboard"><color rgba="0.72 0.55 0.35 1"/></material>
  <material name="tape"><color rgba="0.85 0.75 0.55 1"/></material>
  <link name="carton_0">
    <inertial><origin xyz="0 0 0.06"/><mass value="2"/><inertia ixx="0.0105" ixy="0" ixz="0" iyy="0.00667" iyz="0" izz="0.0123"/></inertial>
    <visual><origin xyz="0 0 0.06"/><geometry><box size="0.16 0.218 0.119"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0 0 0.1195"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0 0 0.06"/><geometry><box size="0.16 0.218 0.119"/></geometry></collision>
  </link>
  <link name="carton_1">
    <inertial><origin xyz="0.003 0 0.18"/><mass value="2"/><inertia ixx="0.0105" ixy="0" ixz="0" iyy="0.00667" iyz="0" izz="0.0123"/></inertial>
    <visual><origin xyz="0.003 0 0.18"/><geometry><box size="0.16 0.218 0.119"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0.003 0 0.2395"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0.003 0 0.18"/><geometry><box size="0.16 0.218 0.119"/></geometry></collision>
  </link>
  <link name="carton_2">
    <inertial><origin xyz="0 0 0.3"/><mass value="2"/><inertia ixx="0.0105" ixy="0" ixz="0" iyy="0.00667" iyz="0" izz="0.0123"/></inertial>
    <visual><origin xyz="0 0 0.3"/><geometry><box size="0.16 0.218 0.119"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0 0 0.3595"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0 0 0.3"/><geometry><box size="0.16 0.218 0.119"/></geometry></collision>
  </link>
  <joint name="carton_1_joint" type="fixed"><parent link="carton_0"/><child link="carton_1"/><origin xyz="0 0 0"/></joint>
  <joint name="carton_2_joint" type="fixed"><parent link="carton_0"/><child link="carton_2"/><origin xyz="0 0 0"/></joint>
</robot>
