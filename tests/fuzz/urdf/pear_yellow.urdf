<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A pear (r 3.5 cm, 10 cm tall); a flat-bottomed cylinder collides. -->
<robot name="pear_yellow">
  <material name="yellow"><color rgba="0.78 0.80 0.25 1"/></material>
  <material name="brown"><color rgba="0.55 0.38 0.22 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.18"/><inertia ixx="0.000174" ixy="0" ixz="0" iyy="0.000174" iyz="0" izz="0.000104"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="meshes/pear.obj"/></geometry><material name="yellow"/></visual>
    <visual><origin xyz="0 0 0.105"/><geometry><cylinder radius="0.0025" length="0.02"/></geometry><material name="brown"/></visual>
    <collision><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.03" length="0.09"/></geometry></collision>
  </link>
</robot>
