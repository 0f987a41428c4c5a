<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A bowl (r 7.5 cm, 6 cm tall); it collides as a squat cylinder. -->
<robot name="bowl_yellow">
  <material name="yellow"><color rgba="0.92 0.78 0.12 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.25"/><inertia ixx="0.000427" ixy="0" ixz="0" iyy="0.000427" iyz="0" izz="0.000703"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="meshes/bowl.obj"/></geometry><material name="yellow"/></visual>
    <collision><origin xyz="0 0 0.006"/><geometry><cylinder radius="0.055" length="0.012"/></geometry></collision>
    <collision><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.075" length="0.03"/></geometry></collision>
  </link>
</robot>
