<?xml version="1.0"?>
<!-- A work table, 1.4 x 1.2 m, top surface at z = 0.75 m above its root frame. -->
<robot name="table">
  <material name="wood"><color rgba="0.62 0.45 0.30 1"/></material>
  <material name="steel"><color rgba="0.35 0.36 0.38 1"/></material>
  <link name="top">
    <visual><origin xyz="0 0 0.73"/><geometry><box size="1.4 1.2 0.04"/></geometry><material name="wood"/></visual>
    <collision><origin xyz="0 0 0.73"/><geometry><box size="1.4 1.2 0.04"/></geometry></collision>
  </link>
  <link name="legs">
    <visual><origin xyz="0.65 0.55 0.355"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.65 -0.55 0.355"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.65 0.55 0.355"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.65 -0.55 0.355"/><geometry><box size="0.05 0.05 0.71"/></geometry><material name="steel"/></visual>
  </link>
  <joint name="top_to_legs" type="fixed"><parent link="top"/><child link="legs"/></joint>
</robot>
