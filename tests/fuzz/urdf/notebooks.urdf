<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A stack of five notebooks (18 x 25 cm, 12 cm high, 5 kg); each notebook its own link. -->
<robot name="notebooks">
  <material name="paper"><color rgba="0.96 0.95 0.90 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="nb_red"><color rgba="0.75 0.20 0.15 1"/></material>
  <material name="nb_blue"><color rgba="0.20 0.35 0.70 1"/></material>
  <material name="nb_green"><color rgba="0.20 0.55 0.30 1"/></material>
  <material name="nb_yellow"><color rgba="0.85 0.70 0.20 1"/></material>
  <material name="nb_grey"><color rgba="0.45 0.45 0.50 1"/></material>
  <link name="notebook_0">
    <inertial><origin xyz="0 0 0.012"/><mass value="1"/><inertia ixx="0.00526" ixy="0" ixz="0" iyy="0.00275" iyz="0" izz="0.00791"/></inertial>
    <visual><origin xyz="0 0 0.0015"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_red"/></visual>
    <visual><origin xyz="0 0 0.0225"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_red"/></visual>
    <visual><origin xyz="0.002 0 0.012"/><geometry><box size="0.172 0.244 0.018"/></geometry><material name="paper"/></visual>
    <visual><origin xyz="-0.086 0 0.012"/><geometry><box size="0.008 0.25 0.024"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.012"/><geometry><box size="0.18 0.25 0.024"/></geometry></collision>
  </link>
  <link name="notebook_1">
    <inertial><origin xyz="0 0 0.012"/><mass value="1"/><inertia ixx="0.00526" ixy="0" ixz="0" iyy="0.00275" iyz="0" izz="0.00791"/></inertial>
    <visual><origin xyz="0 0 0.0015"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_blue"/></visual>
    <visual><origin xyz="0 0 0.0225"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_blue"/></visual>
    <visual><origin xyz="0.002 0 0.012"/><geometry><box size="0.172 0.244 0.018"/></geometry><material name="paper"/></visual>
    <visual><origin xyz="-0.086 0 0.012"/><geometry><box size="0.008 0.25 0.024"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.012"/><geometry><box size="0.18 0.25 0.024"/></geometry></collision>
  </link>
  <link name="notebook_2">
    <inertial><origin xyz="0 0 0.012"/><mass value="1"/><inertia ixx="0.00526" ixy="0" ixz="0" iyy="0.00275" iyz="0" izz="0.00791"/></inertial>
    <visual><origin xyz="0 0 0.0015"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_green"/></visual>
    <visual><origin xyz="0 0 0.0225"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_green"/></visual>
    <visual><origin xyz="0.002 0 0.012"/><geometry><box size="0.172 0.244 0.018"/></geometry><material name="paper"/></visual>
    <visual><origin xyz="-0.086 0 0.012"/><geometry><box size="0.008 0.25 0.024"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.012"/><geometry><box size="0.18 0.25 0.024"/></geometry></collision>
  </link>
  <link name="notebook_3">
    <inertial><origin xyz="0 0 0.012"/><mass value="1"/><inertia ixx="0.00526" ixy="0" ixz="0" iyy="0.00275" iyz="0" izz="0.00791"/></inertial>
    <visual><origin xyz="0 0 0.0015"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_yellow"/></visual>
    <visual><origin xyz="0 0 0.0225"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_yellow"/></visual>
    <visual><origin xyz="0.002 0 0.012"/><geometry><box size="0.172 0.244 0.018"/></geometry><material name="paper"/></visual>
    <visual><origin xyz="-0.086 0 0.012"/><geometry><box size="0.008 0.25 0.024"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.012"/><geometry><box size="0.18 0.25 0.024"/></geometry></collision>
  </link>
  <link name="notebook_4">
    <inertial><origin xyz="0 0 0.012"/><mass value="1"/><inertia ixx="0.00526" ixy="0" ixz="0" iyy="0.00275" iyz="0" izz="0.00791"/></inertial>
    <visual><origin xyz="0 0 0.0015"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_grey"/></visual>
    <visual><origin xyz="0 0 0.0225"/><geometry><box size="0.18 0.25 0.003"/></geometry><material name="nb_grey"/></visual>
    <visual><origin xyz="0.002 0 0.012"/><geometry><box size="0.172 0.244 0.018"/></geometry><material name="paper"/></visual>
    <visual><origin xyz="-0.086 0 0.012"/><geometry><box size="0.008 0.25 0.024"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.012"/><geometry><box size="0.18 0.25 0.024"/></geometry></collision>
  </link>
  <joint name="notebook_1_joint" type="fixed"><parent link="notebook_0"/><child link="notebook_1"/><origin xyz="0 0.003 0.024"/></joint>
  <joint name="notebook_2_joint" type="fixed"><parent link="notebook_1"/><child link="notebook_2"/><origin xyz="0.004 -0.003 0.024"/></joint>
  <joint name="notebook_3_joint" type="fixed"><parent link="notebook_2"/><child link="notebook_3"/><origin xyz="-0.004 0.003 0.024"/></joint>
  <joint name="notebook_4_joint" type="fixed"><parent link="notebook_3"/><child link="notebook_4"/><origin xyz="0 -0.003 0.024"/></joint>
</robot>
