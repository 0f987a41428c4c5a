<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A bottle (r 3.5 cm, 23 cm tall) with its cap as its own link. -->
<robot name="bottle_green">
  <material name="green"><color rgba="0.15 0.60 0.20 1"/></material>
  <material name="white"><color rgba="0.92 0.92 0.90 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.08"/><mass value="0.4"/><inertia ixx="0.00146" ixy="0" ixz="0" iyy="0.00146" iyz="0" izz="0.000245"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="meshes/bottle.obj"/></geometry><material name="green"/></visual>
    <collision><origin xyz="0 0 0.075"/><geometry><cylinder radius="0.035" length="0.15"/></geometry></collision>
    <collision><origin xyz="0 0 0.18"/><geometry><cylinder radius="0.016" length="0.06"/></geometry></collision>
  </link>
  <link name="cap">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.01"/><inertia ixx="1.06e-06" ixy="0" ixz="0" iyy="1.06e-06" iyz="0" izz="1.45e-06"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.017" length="0.02"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.017" length="0.02"/></geometry></collision>
  </link>
  <joint name="cap_joint" type="fixed"><parent link="body"/><child link="cap"/><origin xyz="0 0 0.208"/></joint>
</robot>
