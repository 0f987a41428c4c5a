<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A low bookshelf (18 x 40 x 30 cm, 7 kg) with a back panel, a middle board and two books, each book its own link. -->
<robot name="shelf">
  <material name="wood"><color rgba="0.62 0.45 0.28 1"/></material>
  <material name="green"><color rgba="0.15 0.60 0.20 1"/></material>
  <material name="red"><color rgba="0.80 0.12 0.10 1"/></material>
  <link name="frame">
    <inertial><origin xyz="0 0 0.15"/><mass value="7"/><inertia ixx="0.146" ixy="0" ixz="0" iyy="0.0714" iyz="0" izz="0.112"/></inertial>
    <visual><origin xyz="0 0.191 0.15"/><geometry><box size="0.18 0.018 0.3"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 -0.191 0.15"/><geometry><box size="0.18 0.018 0.3"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 0 0.009"/><geometry><box size="0.18 0.364 0.018"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 0 0.291"/><geometry><box size="0.18 0.364 0.018"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 0 0.15"/><geometry><box size="0.18 0.364 0.018"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="-0.081 0 0.15"/><geometry><box size="0.018 0.364 0.264"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0.191 0.15"/><geometry><box size="0.18 0.018 0.3"/></geometry></collision>
    <collision><origin xyz="0 -0.191 0.15"/><geometry><box size="0.18 0.018 0.3"/></geometry></collision>
    <collision><origin xyz="0 0 0.009"/><geometry><box size="0.18 0.364 0.018"/></geometry></collision>
    <collision><origin xyz="0 0 0.291"/><geometry><box size="0.18 0.364 0.018"/></geometry></collision>
    <collision><origin xyz="0 0 0.15"/><geometry><box size="0.18 0.364 0.018"/></geometry></collision>
    <collision><origin xyz="-0.081 0 0.15"/><geometry><box size="0.018 0.364 0.264"/></geometry></collision>
  </link>
  <link name="book_0">
    <inertial><origin xyz="0 0 0"/><mass value="0.3"/><inertia ixx="0.000342" ixy="0" ixz="0" iyy="0.000793" iyz="0" izz="0.00053"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.14 0.04 0.11"/></geometry><material name="green"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.14 0.04 0.11"/></geometry></collision>
  </link>
  <link name="book_1">
    <inertial><origin xyz="0 0 0"/><mass value="0.3"/><inertia ixx="0.000313" ixy="0" ixz="0" iyy="0.000673" iyz="0" izz="0.000485"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.13 0.05 0.1"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.13 0.05 0.1"/></geometry></collision>
  </link>
  <joint name="book_0_joint" type="fixed"><parent link="frame"/><child link="book_0"/><origin xyz="0 -0.08 0.073"/></joint>
  <joint name="book_1_joint" type="fixed"><parent link="frame"/><child link="book_1"/><origin xyz="0 0.1 0.209"/></joint>
</robot>
