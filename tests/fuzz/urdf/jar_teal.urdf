<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A jar (r 4.5 cm, 12 cm tall) with its lid as its own link. -->
<robot name="jar_teal">
  <material name="teal"><color rgba="0.10 0.55 0.55 1"/></material>
  <material name="metal"><color rgba="0.75 0.76 0.78 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.4"/><inertia ixx="0.000536" ixy="0" ixz="0" iyy="0.000536" iyz="0" izz="0.000405"/></inertial>
    <visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.045" length="0.1"/></geometry><material name="teal"/></visual>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.045" length="0.1"/></geometry></collision>
  </link>
  <link name="lid">
    <inertial><origin xyz="0 0 0.01"/><mass value="0.03"/><inertia ixx="1.76e-05" ixy="0" ixz="0" iyy="1.76e-05" iyz="0" izz="3.31e-05"/></inertial>
    <visual><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.047" length="0.02"/></geometry><material name="metal"/></visual>
    <collision><origin xyz="0 0 0.01"/><geometry><cylinder radius="0.047" length="0.02"/></geometry></collision>
  </link>
  <joint name="lid_joint" type="fixed"><parent link="body"/><child link="lid"/><origin xyz="0 0 0.1"/></joint>
</robot>
