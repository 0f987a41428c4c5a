<?xml version="1.0"?>
<!--
  A light cup with a handle, for the get_ice_from_fridge task (a floating body).

  Root frame: the cup's centre, +z up the cup's axis, the handle on +x. The cup is 0.07 across
  (radius 0.035) and 0.09 tall; its collision is a solid cylinder. The handle (own link) is a
  loop from radius 0.034 to 0.074, 0.012 thick, from z -0.025 to 0.04: the expert grasps it from
  above with the fingers across its thickness, so that the hand stays off the cup's opening.
-->
<robot name="cup">
  <material name="cup"><color rgba="0.85 0.25 0.22 1"/></material>
  <material name="inside"><color rgba="0.45 0.12 0.10 1"/></material>

  <link name="body">
    <inertial><mass value="0.1"/>
      <inertia ixx="0.000098" ixy="0" ixz="0" iyy="0.000098" iyz="0" izz="0.000061"/></inertial>
    <visual><geometry><mesh filename="meshes/cup_body.obj"/></geometry><material name="cup"/></visual>
    <collision><geometry><cylinder radius="0.035" length="0.09"/></geometry></collision>
  </link>

  <link name="handle">
    <inertial><origin xyz="0.054 0 0.0075"/><mass value="0.01"/>
      <inertia ixx="0.000004" ixy="0" ixz="0" iyy="0.000005" iyz="0" izz="0.0000015"/></inertial>
    <visual><origin xyz="0.0535 0 0.035"/><geometry><box size="0.039 0.012 0.01"/></geometry><material name="cup"/></visual>
    <visual><origin xyz="0.0535 0 -0.02"/><geometry><box size="0.039 0.012 0.01"/></geometry><material name="cup"/></visual>
    <visual><origin xyz="0.068 0 0.0075"/><geometry><box size="0.012 0.012 0.065"/></geometry><material name="cup"/></visual>
    <collision><origin xyz="0.054 0 0.0075"/><geometry><box size="0.04 0.012 0.065"/></geometry></collision>
  </link>
  <joint name="handle_mount" type="fixed">
    <parent link="body"/><child link="handle"/>
  </joint>
</robot>
