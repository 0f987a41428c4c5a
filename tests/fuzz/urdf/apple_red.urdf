<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. An apple (r 4 cm); a flat-bottomed cylinder collides, so it stands instead of rolling. -->
<robot name="apple_red">
  <material name="red"><color rgba="0.80 0.12 0.10 1"/></material>
  <material name="brown"><color rgba="0.55 0.38 0.22 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.038"/><mass value="0.2"/><inertia ixx="0.000168" ixy="0" ixz="0" iyy="0.000168" iyz="0" izz="0.000144"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="meshes/apple.obj"/></geometry><material name="red"/></visual>
    <visual><origin xyz="0 0 0.08"/><geometry><cylinder radius="0.003" length="0.02"/></geometry><material name="brown"/></visual>
    <collision><origin xyz="0 0 0.038"/><geometry><cylinder radius="0.033" length="0.076"/></geometry></collision>
  </link>
</robot>
