<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A mug (r 4 cm, 9.5 cm tall) with its handle as its own link. -->
<robot name="mug_red">
  <material name="red"><color rgba="0.80 0.12 0.10 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.0475"/><mass value="0.28"/><inertia ixx="0.000323" ixy="0" ixz="0" iyy="0.000323" iyz="0" izz="0.000224"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="meshes/mug_body.obj"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0 0 0.0475"/><geometry><cylinder radius="0.04" length="0.095"/></geometry></collision>
  </link>
  <link name="handle">
    <inertial><origin xyz="0.012 0 0"/><mass value="0.03"/><inertia ixx="9.36e-06" ixy="0" ixz="0" iyy="1.06e-05" iyz="0" izz="1.92e-06"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="meshes/mug_handle.obj"/></geometry><material name="red"/></visual>
    <collision><origin xyz="0.012 0 0"/><geometry><box size="0.025 0.012 0.06"/></geometry></collision>
  </link>
  <joint name="handle_joint" type="fixed"><parent link="body"/><child link="handle"/><origin xyz="0.04 0 0.05"/></joint>
</robot>
