<?xml version="1.0"?>
<!-- The room around the table: a floor and three walls, static. Floor top at z = 0. -->
<robot name="room">
  <material name="floor"><color rgba="0.55 0.50 0.45 1"/></material>
  <material name="wall"><color rgba="0.80 0.82 0.85 1"/></material>
  <link name="floor">
    <visual><origin xyz="0 0 -0.05"/><geometry><box size="6 6 0.1"/></geometry><material name="floor"/></visual>
    <collision><origin xyz="0 0 -0.05"/><geometry><box size="6 6 0.1"/></geometry></collision>
    <visual><origin xyz="-2.5 0 1.5"/><geometry><box size="0.1 6 3"/></geometry><material name="wall"/></visual>
    <visual><origin xyz="0 2.5 1.5"/><geometry><box size="6 0.1 3"/></geometry><material name="wall"/></visual>
    <visual><origin xyz="0 -2.5 1.5"/><geometry><box size="6 0.1 3"/></geometry><material name="wall"/></visual>
    <visual><origin xyz="2.5 0 1.5"/><geometry><box size="0.1 6 3"/></geometry><material name="wall"/></visual>
  </link>
</robot>
