<?xml version="1.0"?>
<!-- Written by tools/make_object_urdfs.py. A gable-topped milk carton (7 x 7 x 21 cm). -->
<robot name="milk_carton_white">
  <material name="white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="blue"><color rgba="0.15 0.30 0.80 1"/></material>
  <link name="body">
    <inertial><origin xyz="0 0 0.085"/><mass value="0.35"/><inertia ixx="0.000986" ixy="0" ixz="0" iyy="0.000986" iyz="0" izz="0.000286"/></inertial>
    <visual><origin xyz="0 0 0.085"/><geometry><box size="0.07 0.07 0.17"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 0 0.17" rpy="0.7854 0 0"/><geometry><box size="0.06993 0.0495 0.0495"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.036 0 0.09"/><geometry><box size="0.002 0.056 0.05"/></geometry><material name="blue"/></visual>
    <visual><origin xyz="0 0 0.205"/><geometry><box size="0.06993 0.006 0.035"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.085"/><geometry><box size="0.07 0.07 0.17"/></geometry></collision>
    <collision><origin xyz="0 0 0.17" rpy="0.7854 0 0"/><geometry><box size="0.06993 0.0495 0.0495"/></geometry></collision>
  </link>
</robot>
