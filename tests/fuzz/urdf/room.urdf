<?xml version="1.0"?>
<!-- The room around the table: a floor and four walls, static, each its own part. Floor top
     at z = 0. -->
<robot name="room">
  <material name="floor"><color rgba="0.55 0.50 0.45 1"/></material>
  <material name="wall"><color rgba="0.80 0.82 0.85 1"/></material>
  <material name="wall_side"><color rgba="0.74 0.78 0.80 1"/></material>
  <link name="floor">
    <visual><origin xyz="0 0 -0.05"/><geometry><box size="6 6 0.1"/></geometry><material name="floor"/></visual>
    <collision><origin xyz="0 0 -0.05"/><geometry><box size="6 6 0.1"/></geometry></collision>
  </link>
  <link name="wall_back"><visual><origin xyz="-2.5 0 1.5"/><geometry><box size="0.1 6 3"/></geometry><material name="wall"/></visual></link>
  <link name="wall_front"><visual><origin xyz="2.5 0 1.5"/><geometry><box size="0.1 6 3"/></geometry><material name="wall"/></visual></link>
  <link name="wall_left"><visual><origin xyz="0 2.5 1.5"/><geometry><box size="6 0.1 3"/></geometry><material name="wall_side"/></visual></link>
  <link name="wall_right"><visual><origin xyz="0 -2.5 1.5"/><geometry><box size="6 0.1 3"/></geometry><material name="wall_side"/></visual></link>
  <joint name="floor_to_wall_back" type="fixed"><parent link="floor"/><child link="wall_back"/></joint>
  <joint name="floor_to_wall_front" type="fixed"><parent link="floor"/><child link="wall_front"/></joint>
  <joint name="floor_to_wall_left" type="fixed"><parent link="floor"/><child link="wall_left"/></joint>
  <joint name="floor_to_wall_right" type="fixed"><parent link="floor"/><child link="wall_right"/></joint>
</robot>
