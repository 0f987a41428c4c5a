<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A low drawer cabinet (20 x 36 x 20 cm, 8 kg): the carcass and two drawers, each drawer its own link (fixed: it does not open). -->
<robot name="drawer_cabinet">
  <material name="wood"><color rgba="0.62 0.45 0.28 1"/></material>
  <material name="white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="metal"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.1"/><mass value="7"/><inertia ixx="0.0989" ixy="0" ixz="0" iyy="0.0467" iyz="0" izz="0.0989"/></inertial>
    <visual><origin xyz="0 0 0.1925"/><geometry><box size="0.2 0.36 0.015"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 0.1725 0.0925"/><geometry><box size="0.2 0.015 0.185"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0 -0.1725 0.0925"/><geometry><box size="0.2 0.015 0.185"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="-0.0925 0 0.0925"/><geometry><box size="0.015 0.33 0.185"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0.0075 0 0.0075"/><geometry><box size="0.185 0.33 0.015"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0.0075 0 0.098"/><geometry><box size="0.185 0.33 0.01"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.2 0.36 0.2"/></geometry></collision>
  </link>
  <link name="drawer_0">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.00473" ixy="0" ixz="0" iyy="0.000307" iyz="0" izz="0.00443"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.012 0.326 0.085"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.012 0 0"/><geometry><box size="0.012 0.08 0.014"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.012 0.326 0.085"/></geometry></collision>
  </link>
  <link name="drawer_1">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.00473" ixy="0" ixz="0" iyy="0.000307" iyz="0" izz="0.00443"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.012 0.326 0.085"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.012 0 0"/><geometry><box size="0.012 0.08 0.014"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.012 0.326 0.085"/></geometry></collision>
  </link>
  <joint name="drawer_0_joint" type="fixed"><parent link="body"/><child link="drawer_0"/><origin xyz="0.094 0 0.0595"/></joint>
  <joint name="drawer_1_joint" type="fixed"><parent link="body"/><child link="drawer_1"/><origin xyz="0.094 0 0.1475"/></joint>
</robot>
