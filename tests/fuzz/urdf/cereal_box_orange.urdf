<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A cereal box (8 x 16 x 22 cm). -->
<robot name="cereal_box_orange">
  <material name="orange"><color rgba="0.95 0.50 0.10 1"/></material>
  <material name="white"><color rgba="0.92 0.92 0.90 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.11"/><mass value="0.4"/><inertia ixx="0.00247" ixy="0" ixz="0" iyy="0.00183" iyz="0" izz="0.00107"/></inertial>
    <visual><origin xyz="0 0 0.11"/><geometry><box size="0.08 0.16 0.22"/></geometry><material name="orange"/></visual>
    <visual><origin xyz="0.041 0 0.14"/><geometry><box size="0.002 0.11 0.07"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.11"/><geometry><box size="0.08 0.16 0.22"/></geometry></collision>
  </link>
</robot>
