<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A wall of 6 cartons, two wide and 3 high (16 x 44 x 39 cm, 9 kg); each carton its own link. -->
<robot name="box_wall_tall">
  <material name="cardboard"><color rgba="0.72 0.55 0.35 1"/></material>
  <material name="tape"><color rgba="0.85 0.75 0.55 1"/></material>
  <link name="carton_0">
    <inertial><origin xyz="0 -0.11 0.065"/><mass value="1.5"/><inertia ixx="0.00816" ixy="0" ixz="0" iyy="0.00531" iyz="0" izz="0.00925"/></inertial>
    <visual><origin xyz="0 -0.11 0.065"/><geometry><box size="0.16 0.218 0.129"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0 -0.11 0.1295"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0 -0.11 0.065"/><geometry><box size="0.16 0.218 0.129"/></geometry></collision>
  </link>
  <link name="carton_1">
    <inertial><origin xyz="0 0.11 0.065"/><mass value="1.5"/><inertia ixx="0.00816" ixy="0" ixz="0" iyy="0.00531" iyz="0" izz="0.00925"/></inertial>
    <visual><origin xyz="0 0.11 0.065"/><geometry><box size="0.16 0.218 0.129"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0 0.11 0.1295"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0 0.11 0.065"/><geometry><box size="0.16 0.218 0.129"/></geometry></collision>
  </link>
  <link name="carton_2">
    <inertial><origin xyz="0.003 -0.11 0.195"/><mass value="1.5"/><inertia ixx="0.00816" ixy="0" ixz="0" iyy="0.00531" iyz="0" izz="0.00925"/></inertial>
    <visual><origin xyz="0.003 -0.11 0.195"/><geometry><box size="0.16 0.218 0.129"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0.003 -0.11 0.2595"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0.003 -0.11 0.195"/><geometry><box size="0.16 0.218 0.129"/></geometry></collision>
  </link>
  <link name="carton_3">
    <inertial><origin xyz="0.003 0.11 0.195"/><mass value="1.5"/><inertia ixx="0.00816" ixy="0" ixz="0" iyy="0.00531" iyz="0" izz="0.00925"/></inertial>
    <visual><origin xyz="0.003 0.11 0.195"/><geometry><box size="0.16 0.218 0.129"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0.003 0.11 0.2595"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0.003 0.11 0.195"/><geometry><box size="0.16 0.218 0.129"/></geometry></collision>
  </link>
  <link name="carton_4">
    <inertial><origin xyz="0 -0.11 0.325"/><mass value="1.5"/><inertia ixx="0.00816" ixy="0" ixz="0" iyy="0.00531" iyz="0" izz="0.00925"/></inertial>
    <visual><origin xyz="0 -0.11 0.325"/><geometry><box size="0.16 0.218 0.129"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0 -0.11 0.3895"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0 -0.11 0.325"/><geometry><box size="0.16 0.218 0.129"/></geometry></collision>
  </link>
  <link name="carton_5">
    <inertial><origin xyz="0 0.11 0.325"/><mass value="1.5"/><inertia ixx="0.00816" ixy="0" ixz="0" iyy="0.00531" iyz="0" izz="0.00925"/></inertial>
    <visual><origin xyz="0 0.11 0.325"/><geometry><box size="0.16 0.218 0.129"/></geometry><material name="cardboard"/></visual>
    <visual><origin xyz="0 0.11 0.3895"/><geometry><box size="0.162 0.05 0.003"/></geometry><material name="tape"/></visual>
    <collision><origin xyz="0 0.11 0.325"/><geometry><box size="0.16 0.218 0.129"/></geometry></collision>
  </link>
  <joint name="carton_1_joint" type="fixed"><parent link="carton_0"/><child link="carton_1"/><origin xyz="0 0 0"/></joint>
  <joint name="carton_2_joint" type="fixed"><parent link="carton_0"/><child link="carton_2"/><origin xyz="0 0 0"/></joint>
  <joint name="carton_3_joint" type="fixed"><parent link="carton_0"/><child link="carton_3"/><origin xyz="0 0 0"/></joint>
  <joint name="carton_4_joint" type="fixed"><parent link="carton_0"/><child link="carton_4"/><origin xyz="0 0 0"/></joint>
  <joint name="carton_5_joint" type="fixed"><parent link="carton_0"/><child link="carton_5"/><origin xyz="0 0 0"/></joint>
</robot>
