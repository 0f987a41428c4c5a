<?xml version="1.0"?>
<!--
  A compact two-door fridge with an ice dispenser, for the get_ice_from_fridge task.

  Root frame F: bottom centre of the cabinet, +x out of the front, +z up; seen from the front,
  door_left is on the -y side. Outer size 0.35 wide x 0.395 deep (doors and dispenser
  included) x 0.55 tall. Every visible piece is its own link so that the segmentation is
  fine-grained: body, grille, door_left, door_right, handle_left, handle_right, dispenser
  (the housing around the recess), drip_tray, nozzle, display, tongue.

  The dispenser sits on door_left. Its frame D (fixed to the door, axes as F when the door is
  closed) is at F (0.17, -0.086, 0.13): the bottom centre of the recess on the door's front
  face. The recess is 0.10 wide, 0.035 deep, open from D z 0.03 (drip tray top) to 0.20 (cap).
  The tongue is a paddle on a prismatic joint (axis -x of D: pushing it into the door is
  positive), 0 .. 0.015 m, held by dry friction (no return spring). The nozzle hangs from the
  cap at D (0.028, 0, 0.19). Scripts (scenes/tasks/get_ice_from_fridge.cc) use these numbers.

  Doors hinge on their outer edges and open outwards (0 = closed .. 1.9 rad); they stay closed
  in this task and are held by hinge friction.
-->
<robot name="fridge">
  <material name="cabinet"><color rgba="0.90 0.91 0.93 1"/></material>
  <material name="door"><color rgba="0.80 0.83 0.87 1"/></material>
  <material name="steel"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="dark"><color rgba="0.16 0.17 0.19 1"/></material>
  <material name="tray"><color rgba="0.38 0.40 0.43 1"/></material>
  <material name="tongue"><color rgba="0.35 0.62 0.85 1"/></material>
  <material name="nozzle"><color rgba="0.08 0.08 0.09 1"/></material>
  <material name="screen"><color rgba="0.10 0.45 0.70 1"/></material>

  <!-- ============================================================== cabinet -->
  <link name="body">
    <inertial><origin xyz="-0.02 0 0.275"/><mass value="17.0"/>
      <inertia ixx="0.602" ixy="0" ixz="0" iyy="0.556" iyz="0" izz="0.301"/></inertial>
    <visual><origin xyz="-0.02 0 0.275"/><geometry><box size="0.30 0.35 0.55"/></geometry><material name="cabinet"/></visual>
    <collision><origin xyz="-0.02 0 0.275"/><geometry><box size="0.30 0.35 0.55"/></geometry></collision>
  </link>

  <link name="grille">
    <inertial><origin xyz="0.1475 0 0.0225"/><mass value="0.3"/>
      <inertia ixx="0.00292" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00292"/></inertial>
    <visual><origin xyz="0.1475 0 0.0225"/><geometry><box size="0.035 0.34 0.035"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.1475 0 0.0225"/><geometry><box size="0.035 0.34 0.035"/></geometry></collision>
  </link>
  <joint name="grille_mount" type="fixed">
    <parent link="body"/><child link="grille"/>
  </joint>

  <!-- ============================================================== doors -->
  <link name="door_left">
    <inertial><origin xyz="0.02 0.0865 0.25"/><mass value="1.5"/>
      <inertia ixx="0.0349" ixy="0" ixz="0" iyy="0.0315" iyz="0" izz="0.0039"/></inertial>
    <visual><origin xyz="0.02 0.0865 0.25"/><geometry><box size="0.04 0.171 0.5"/></geometry><material name="door"/></visual>
    <collision><origin xyz="0.02 0.0865 0.25"/><geometry><box size="0.04 0.171 0.5"/></geometry></collision>
  </link>
  <joint name="door_left_hinge" type="revolute">
    <parent link="body"/><child link="door_left"/>
    <origin xyz="0.13 -0.175 0.045"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.9" effort="20" velocity="2"/>
    <dynamics damping="0.1" friction="1.5"/>
  </joint>

  <link name="door_right">
    <inertial><origin xyz="0.02 -0.0865 0.25"/><mass value="1.5"/>
      <inertia ixx="0.0349" ixy="0" ixz="0" iyy="0.0315" iyz="0" izz="0.0039"/></inertial>
    <visual><origin xyz="0.02 -0.0865 0.25"/><geometry><box size="0.04 0.171 0.5"/></geometry><material name="door"/></visual>
    <collision><origin xyz="0.02 -0.0865 0.25"/><geometry><box size="0.04 0.171 0.5"/></geometry></collision>
  </link>
  <joint name="door_right_hinge" type="revolute">
    <parent link="body"/><child link="door_right"/>
    <origin xyz="0.13 0.175 0.045"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.9" effort="20" velocity="2"/>
    <dynamics damping="0.1" friction="1.5"/>
  </joint>

  <!-- Handles: a bar on two standoffs near each door's free edge. The left one sits above the
       dispenser. Link frames at the bar's centre height on the door's front face. -->
  <link name="handle_left">
    <inertial><origin xyz="0.0155 0 0"/><mass value="0.08"/>
      <inertia ixx="0.00007" ixy="0" ixz="0" iyy="0.00007" iyz="0" izz="0.00001"/></inertial>
    <visual><origin xyz="0.025 0 0"/><geometry><box size="0.012 0.014 0.10"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.0095 0 0.04"/><geometry><box size="0.019 0.01 0.01"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.0095 0 -0.04"/><geometry><box size="0.019 0.01 0.01"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.0155 0 0"/><geometry><box size="0.031 0.014 0.10"/></geometry></collision>
  </link>
  <joint name="handle_left_mount" type="fixed">
    <parent link="door_left"/><child link="handle_left"/>
    <origin xyz="0.04 0.155 0.435"/>
  </joint>

  <link name="handle_right">
    <inertial><origin xyz="0.0155 0 0"/><mass value="0.15"/>
      <inertia ixx="0.00085" ixy="0" ixz="0" iyy="0.00085" iyz="0" izz="0.000014"/></inertial>
    <visual><origin xyz="0.025 0 0"/><geometry><box size="0.012 0.014 0.26"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.0095 0 0.11"/><geometry><box size="0.019 0.01 0.01"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.0095 0 -0.11"/><geometry><box size="0.019 0.01 0.01"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.0155 0 0"/><geometry><box size="0.031 0.014 0.26"/></geometry></collision>
  </link>
  <joint name="handle_right_mount" type="fixed">
    <parent link="door_right"/><child link="handle_right"/>
    <origin xyz="0.04 -0.155 0.30"/>
  </joint>

  <!-- ============================================================== ice dispenser -->
  <!-- The housing: two side walls, the cap over the recess and a dark back panel. -->
  <link name="dispenser">
    <inertial><origin xyz="0.021 0 0.12"/><mass value="0.4"/>
      <inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0021" iyz="0" izz="0.00062"/></inertial>
    <visual><origin xyz="0.0175 -0.0575 0.1"/><geometry><box size="0.035 0.015 0.2"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.0175 0.0575 0.1"/><geometry><box size="0.035 0.015 0.2"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.021 0 0.2225"/><geometry><box size="0.042 0.13 0.045"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.001 0 0.115"/><geometry><box size="0.002 0.10 0.17"/></geometry><material name="nozzle"/></visual>
    <collision><origin xyz="0.0175 -0.0575 0.1"/><geometry><box size="0.035 0.015 0.2"/></geometry></collision>
    <collision><origin xyz="0.0175 0.0575 0.1"/><geometry><box size="0.035 0.015 0.2"/></geometry></collision>
    <collision><origin xyz="0.021 0 0.2225"/><geometry><box size="0.042 0.13 0.045"/></geometry></collision>
  </link>
  <joint name="dispenser_mount" type="fixed">
    <parent link="door_left"/><child link="dispenser"/>
    <origin xyz="0.04 0.089 0.085"/>
  </joint>

  <link name="drip_tray">
    <inertial><origin xyz="0.025 0 0.015"/><mass value="0.1"/>
      <inertia ixx="0.000091" ixy="0" ixz="0" iyy="0.000028" iyz="0" izz="0.0001"/></inertial>
    <visual><origin xyz="0.025 0 0.0145"/><geometry><box size="0.05 0.10 0.029"/></geometry><material name="tray"/></visual>
    <!-- Grate bars on top. -->
    <visual><origin xyz="0.025 -0.03 0.0295"/><geometry><box size="0.044 0.006 0.001"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.025 -0.01 0.0295"/><geometry><box size="0.044 0.006 0.001"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.025 0.01 0.0295"/><geometry><box size="0.044 0.006 0.001"/></geometry><material name="dark"/></visual>
    <visual><origin xyz="0.025 0.03 0.0295"/><geometry><box size="0.044 0.006 0.001"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0.025 0 0.015"/><geometry><box size="0.05 0.10 0.03"/></geometry></collision>
  </link>
  <joint name="drip_tray_mount" type="fixed">
    <parent link="dispenser"/><child link="drip_tray"/>
  </joint>

  <link name="nozzle">
    <inertial><origin xyz="0.028 0 0.19"/><mass value="0.02"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
    <visual><origin xyz="0.028 0 0.19"/><geometry><cylinder radius="0.012" length="0.02"/></geometry><material name="nozzle"/></visual>
    <collision><origin xyz="0.028 0 0.19"/><geometry><cylinder radius="0.012" length="0.02"/></geometry></collision>
  </link>
  <joint name="nozzle_mount" type="fixed">
    <parent link="dispenser"/><child link="nozzle"/>
  </joint>

  <link name="display">
    <inertial><origin xyz="0.0435 0 0.2225"/><mass value="0.01"/>
      <inertia ixx="0.000006" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000005"/></inertial>
    <visual><origin xyz="0.0435 0 0.2225"/><geometry><box size="0.003 0.08 0.03"/></geometry><material name="screen"/></visual>
  </link>
  <joint name="display_mount" type="fixed">
    <parent link="dispenser"/><child link="display"/>
  </joint>

  <!-- The tongue: a paddle at the back of the recess, front face at D x 0.022 at rest. -->
  <link name="tongue">
    <inertial><mass value="0.03"/>
      <inertia ixx="0.000048" ixy="0" ixz="0" iyy="0.000036" iyz="0" izz="0.000012"/></inertial>
    <visual><geometry><box size="0.006 0.07 0.12"/></geometry><material name="tongue"/></visual>
    <collision><geometry><box size="0.006 0.07 0.12"/></geometry></collision>
  </link>
  <joint name="tongue_slide" type="prismatic">
    <parent link="dispenser"/><child link="tongue"/>
    <origin xyz="0.019 0 0.11"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.015" effort="10" velocity="0.2"/>
    <dynamics damping="0.5" friction="3.0"/>
  </joint>
</robot>
