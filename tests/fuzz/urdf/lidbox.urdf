<?xml version="1.0"?>
<!-- A small articulated box: a lid on a revolute hinge at the back edge, a continuous knob on
     the front and a prismatic push button on the side. Root frame at the bottom centre. -->
<robot name="lidbox">
  <material name="body"><color rgba="0.20 0.45 0.70 1"/></material>
  <material name="lid"><color rgba="0.85 0.60 0.20 1"/></material>
  <material name="knob"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="button"><color rgba="0.80 0.15 0.15 1"/></material>
  <link name="base">
    <inertial><origin xyz="0 0 0.04"/><mass value="2.0"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.007"/></inertial>
    <!-- Bottom and four walls of an open box, 0.16 x 0.12 x 0.08 m. -->
    <visual><origin xyz="0 0 0.005"/><geometry><box size="0.16 0.12 0.01"/></geometry><material name="body"/></visual>
    <visual><origin xyz="0.075 0 0.04"/><geometry><box size="0.01 0.12 0.08"/></geometry><material name="body"/></visual>
    <visual><origin xyz="-0.075 0 0.04"/><geometry><box size="0.01 0.12 0.08"/></geometry><material name="body"/></visual>
    <visual><origin xyz="0 0.055 0.04"/><geometry><box size="0.14 0.01 0.08"/></geometry><material name="body"/></visual>
    <visual><origin xyz="0 -0.055 0.04"/><geometry><box size="0.14 0.01 0.08"/></geometry><material name="body"/></visual>
    <collision><origin xyz="0 0 0.005"/><geometry><box size="0.16 0.12 0.01"/></geometry></collision>
    <collision><origin xyz="0.075 0 0.04"/><geometry><box size="0.01 0.12 0.08"/></geometry></collision>
    <collision><origin xyz="-0.075 0 0.04"/><geometry><box size="0.01 0.12 0.08"/></geometry></collision>
    <collision><origin xyz="0 0.055 0.04"/><geometry><box size="0.14 0.01 0.08"/></geometry></collision>
    <collision><origin xyz="0 -0.055 0.04"/><geometry><box size="0.14 0.01 0.08"/></geometry></collision>
  </link>
  <link name="lid">
    <inertial><origin xyz="0.08 0 0.005"/><mass value="0.2"/><inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0006"/></inertial>
    <visual><origin xyz="0.08 0 0.005"/><geometry><box size="0.16 0.12 0.01"/></geometry><material name="lid"/></visual>
    <visual><origin xyz="0.165 0 0.005"/><geometry><box size="0.012 0.05 0.012"/></geometry><material name="knob"/></visual>
    <collision><origin xyz="0.08 0 0.005"/><geometry><box size="0.16 0.12 0.01"/></geometry></collision>
    <collision><origin xyz="0.165 0 0.005"/><geometry><box size="0.012 0.05 0.012"/></geometry></collision>
  </link>
  <link name="knob">
    <inertial><mass value="0.02"/><inertia ixx="0.000002" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/></inertial>
    <visual><origin xyz="0.008 0 0" rpy="0 1.5707963 0"/><geometry><mesh filename="meshes/knob.obj"/></geometry><material name="knob"/></visual>
    <collision><origin xyz="0.008 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.012" length="0.016"/></geometry></collision>
  </link>
  <link name="button">
    <inertial><mass value="0.01"/><inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
    <visual><origin xyz="0 0.005 0"/><geometry><box size="0.03 0.01 0.02"/></geometry><material name="button"/></visual>
    <collision><origin xyz="0 0.005 0"/><geometry><box size="0.03 0.01 0.02"/></geometry></collision>
  </link>
  <joint name="lid_hinge" type="revolute">
    <parent link="base"/><child link="lid"/><origin xyz="-0.08 0 0.08"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="1.9" effort="5" velocity="3"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="knob_spin" type="continuous">
    <parent link="base"/><child link="knob"/><origin xyz="0.08 0 0.04"/>
    <axis xyz="1 0 0"/><dynamics friction="0.002"/>
  </joint>
  <joint name="button_press" type="prismatic">
    <parent link="base"/><child link="button"/><origin xyz="0 0.06 0.04"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.006" effort="5" velocity="0.1"/>
    <dynamics friction="0.5"/>
  </joint>
</robot>
