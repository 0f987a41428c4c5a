<?xml version="1.0"?>
<!-- A tabletop oven for the open_oven and turn_oven_on tasks. Written for GoS Studio;
     primitives only (no meshes); inertias are those of the boxes and cylinders.

     Frame: origin at the centre of the footprint on the table, +x to the back, the door on
     the -x face (it faces the robot at yaw 0), +y to the left as seen from the front, z up.
     Body 0.36 deep x 0.44 wide x 0.40 tall on 4 cm feet, over a base that lifts the door 14 cm.
     door_hinge: bottom front edge (z = 0.14), axis -y so that q > 0 opens the door outward
       and down; 0 = closed, limit 1.6 rad. Dry friction 2.0 Nm > the door's largest gravity
       torque (~1.4 Nm), so the door stays where it is left.
     knob_0..knob_3: left to right seen from the front, axis -x of the joint frame (out of the
       panel) so that q > 0 turns anti-clockwise seen from the front; 0 = off, limit 4.7 rad.
     button_0, button_1: prismatic push buttons (into the panel, 3 mm travel).
     The control panel leans back 20 deg: the knob axes point up and out of it. -->
<robot name="oven">
  <material name="steel"><color rgba="0.74 0.75 0.77 1"/></material>
  <material name="steel_dark"><color rgba="0.55 0.56 0.58 1"/></material>
  <material name="door"><color rgba="0.80 0.81 0.83 1"/></material>
  <material name="panel"><color rgba="0.10 0.10 0.11 1"/></material>
  <material name="glass"><color rgba="0.06 0.08 0.10 1"/></material>
  <material name="handle"><color rgba="0.14 0.14 0.15 1"/></material>
  <material name="knob"><color rgba="0.86 0.86 0.88 1"/></material>
  <material name="pointer"><color rgba="0.10 0.10 0.10 1"/></material>
  <material name="rubber"><color rgba="0.05 0.05 0.05 1"/></material>
  <material name="cavity"><color rgba="0.22 0.22 0.23 1"/></material>
  <material name="tray"><color rgba="0.38 0.38 0.40 1"/></material>
  <material name="display"><color rgba="0.05 0.30 0.40 1"/></material>
  <material name="button_red"><color rgba="0.80 0.18 0.15 1"/></material>
  <material name="button_green"><color rgba="0.20 0.62 0.30 1"/></material>

  <!-- Shell: bottom plinth, top, sides, back and the ceiling of the cavity. -->
  <link name="body">
    <inertial><origin xyz="0.01 0 0.22"/><mass value="6"/><inertia ixx="1.616e-01" ixy="0" ixz="0" iyy="1.296e-01" iyz="0" izz="1.616e-01"/></inertial>
    <visual><origin xyz="0 0 0.09"/><geometry><box size="0.36 0.44 0.1"/></geometry><material name="steel_dark"/></visual>
    <collision><origin xyz="0 0 0.09"/><geometry><box size="0.36 0.44 0.1"/></geometry></collision>
    <visual><origin xyz="0 0 0.3925"/><geometry><box size="0.36 0.44 0.015"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0 0 0.3925"/><geometry><box size="0.36 0.44 0.015"/></geometry></collision>
    <visual><origin xyz="0 0.2125 0.27"/><geometry><box size="0.36 0.015 0.26"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0 0.2125 0.27"/><geometry><box size="0.36 0.015 0.26"/></geometry></collision>
    <visual><origin xyz="0 -0.2125 0.27"/><geometry><box size="0.36 0.015 0.26"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0 -0.2125 0.27"/><geometry><box size="0.36 0.015 0.26"/></geometry></collision>
    <visual><origin xyz="0.1725 0 0.27"/><geometry><box size="0.015 0.41 0.26"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.1725 0 0.27"/><geometry><box size="0.015 0.41 0.26"/></geometry></collision>
    <visual><origin xyz="0 0 0.3375"/><geometry><box size="0.36 0.41 0.015"/></geometry><material name="cavity"/></visual>
    <collision><origin xyz="0 0 0.3375"/><geometry><box size="0.36 0.41 0.015"/></geometry></collision>
    <visual><origin xyz="0.164 0 0.235"/><geometry><box size="0.002 0.406 0.19"/></geometry><material name="cavity"/></visual>
    <visual><origin xyz="0 0 0.141"/><geometry><box size="0.35 0.406 0.002"/></geometry><material name="cavity"/></visual>
    <visual><origin xyz="0 0.204 0.235"/><geometry><box size="0.35 0.002 0.19"/></geometry><material name="cavity"/></visual>
    <visual><origin xyz="0 -0.204 0.235"/><geometry><box size="0.35 0.002 0.19"/></geometry><material name="cavity"/></visual>
    <visual><origin xyz="0.04 0 0.4005"/><geometry><box size="0.008 0.22 0.001"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="0.065 0 0.4005"/><geometry><box size="0.008 0.22 0.001"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="0.09 0 0.4005"/><geometry><box size="0.008 0.22 0.001"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="0.115 0 0.4005"/><geometry><box size="0.008 0.22 0.001"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="0.14 0 0.4005"/><geometry><box size="0.008 0.22 0.001"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="0.14 0.18 0.02"/><geometry><cylinder radius="0.015" length="0.04"/></geometry><material name="rubber"/></visual>
    <visual><origin xyz="0.14 -0.18 0.02"/><geometry><cylinder radius="0.015" length="0.04"/></geometry><material name="rubber"/></visual>
    <visual><origin xyz="-0.14 0.18 0.02"/><geometry><cylinder radius="0.015" length="0.04"/></geometry><material name="rubber"/></visual>
    <visual><origin xyz="-0.14 -0.18 0.02"/><geometry><cylinder radius="0.015" length="0.04"/></geometry><material name="rubber"/></visual>
    <collision><origin xyz="0 0 0.015"/><geometry><box size="0.30 0.38 0.03"/></geometry></collision>
  </link>

  <!-- Control panel above the door, leaning back 20 deg so that the knobs point up and out.
       Two pods carry the knobs; the display and the buttons sit in a recess between them
       (|y| < 0.05), which leaves room for the hand that grasps the handle from above. -->
  <link name="panel">
    <inertial><origin xyz="-0.18048 0 0.36071"/><mass value="0.4"/><inertia ixx="6.617e-03" ixy="0" ixz="0" iyy="1.842e-04" iyz="0" izz="6.474e-03"/></inertial>
    <visual><origin xyz="-0.18048 0.135 0.36071" rpy="0 0.35 0"/><geometry><box size="0.025 0.17 0.07452"/></geometry><material name="panel"/></visual>
    <collision><origin xyz="-0.18048 0.135 0.36071" rpy="0 0.35 0"/><geometry><box size="0.025 0.17 0.07452"/></geometry></collision>
    <visual><origin xyz="-0.18048 -0.135 0.36071" rpy="0 0.35 0"/><geometry><box size="0.025 0.17 0.07452"/></geometry><material name="panel"/></visual>
    <collision><origin xyz="-0.18048 -0.135 0.36071" rpy="0 0.35 0"/><geometry><box size="0.025 0.17 0.07452"/></geometry></collision>
    <visual><origin xyz="-0.18189 0 0.36123" rpy="0 0.35 0"/><geometry><box size="0.002 0.1 0.07452"/></geometry><material name="panel"/></visual>
  </link>
  <joint name="panel_mount" type="fixed"><parent link="body"/><child link="panel"/></joint>

  <link name="display">
    <inertial><origin xyz="0 0 0"/><mass value="0.02"/><inertia ixx="9.127e-06" ixy="0" ixz="0" iyy="9.667e-07" iyz="0" izz="8.173e-06"/></inertial>
    <visual><origin xyz="-0.001 0 0"/><geometry><box size="0.002 0.07 0.024"/></geometry><material name="display"/></visual>
  </link>
  <joint name="display_mount" type="fixed"><parent link="panel"/><child link="display"/><origin xyz="-0.17778 0 0.37542" rpy="0 0.35 0"/></joint>

  <!-- Knobs: link frame on the panel face at the knob axis (x into the panel); the knob
       sticks out along -x. Cylinder 36 mm x 28 mm with a skirt and a pointer line. -->
  <link name="knob_0">
    <inertial><origin xyz="-0.014 0 0"/><mass value="0.03"/><inertia ixx="4.860e-06" ixy="0" ixz="0" iyy="4.390e-06" iyz="0" izz="4.390e-06"/></inertial>
    <visual><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry><material name="knob"/></visual>
    <collision><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry></collision>
    <visual><origin xyz="-0.002 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.023" length="0.004"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="-0.0285 0 0.008"/><geometry><box size="0.001 0.004 0.014"/></geometry><material name="pointer"/></visual>
  </link>
  <joint name="knob_0_joint" type="revolute"><parent link="panel"/><child link="knob_0"/><origin xyz="-0.19222 0.185 0.365" rpy="0 0.35 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="4.7" effort="1" velocity="6"/><dynamics damping="0.001" friction="0.05"/></joint>

  <link name="knob_1">
    <inertial><origin xyz="-0.014 0 0"/><mass value="0.03"/><inertia ixx="4.860e-06" ixy="0" ixz="0" iyy="4.390e-06" iyz="0" izz="4.390e-06"/></inertial>
    <visual><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry><material name="knob"/></visual>
    <collision><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry></collision>
    <visual><origin xyz="-0.002 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.023" length="0.004"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="-0.0285 0 0.008"/><geometry><box size="0.001 0.004 0.014"/></geometry><material name="pointer"/></visual>
  </link>
  <joint name="knob_1_joint" type="revolute"><parent link="panel"/><child link="knob_1"/><origin xyz="-0.19222 0.085 0.365" rpy="0 0.35 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="4.7" effort="1" velocity="6"/><dynamics damping="0.001" friction="0.05"/></joint>

  <link name="knob_2">
    <inertial><origin xyz="-0.014 0 0"/><mass value="0.03"/><inertia ixx="4.860e-06" ixy="0" ixz="0" iyy="4.390e-06" iyz="0" izz="4.390e-06"/></inertial>
    <visual><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry><material name="knob"/></visual>
    <collision><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry></collision>
    <visual><origin xyz="-0.002 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.023" length="0.004"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="-0.0285 0 0.008"/><geometry><box size="0.001 0.004 0.014"/></geometry><material name="pointer"/></visual>
  </link>
  <joint name="knob_2_joint" type="revolute"><parent link="panel"/><child link="knob_2"/><origin xyz="-0.19222 -0.085 0.365" rpy="0 0.35 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="4.7" effort="1" velocity="6"/><dynamics damping="0.001" friction="0.05"/></joint>

  <link name="knob_3">
    <inertial><origin xyz="-0.014 0 0"/><mass value="0.03"/><inertia ixx="4.860e-06" ixy="0" ixz="0" iyy="4.390e-06" iyz="0" izz="4.390e-06"/></inertial>
    <visual><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry><material name="knob"/></visual>
    <collision><origin xyz="-0.014 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.018" length="0.028"/></geometry></collision>
    <visual><origin xyz="-0.002 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.023" length="0.004"/></geometry><material name="panel"/></visual>
    <visual><origin xyz="-0.0285 0 0.008"/><geometry><box size="0.001 0.004 0.014"/></geometry><material name="pointer"/></visual>
  </link>
  <joint name="knob_3_joint" type="revolute"><parent link="panel"/><child link="knob_3"/><origin xyz="-0.19222 -0.185 0.365" rpy="0 0.35 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="4.7" effort="1" velocity="6"/><dynamics damping="0.001" friction="0.05"/></joint>

  <link name="button_0">
    <inertial><origin xyz="-0.002 0 0"/><mass value="0.01"/><inertia ixx="3.900e-07" ixy="0" ixz="0" iyy="1.333e-07" iyz="0" izz="2.833e-07"/></inertial>
    <visual><origin xyz="-0.002 0 0"/><geometry><box size="0.004 0.018 0.012"/></geometry><material name="button_green"/></visual>
    <collision><origin xyz="-0.002 0 0"/><geometry><box size="0.004 0.018 0.012"/></geometry></collision>
  </link>
  <joint name="button_0_joint" type="prismatic"><parent link="panel"/><child link="button_0"/><origin xyz="-0.18875 0.022 0.34536" rpy="0 0.35 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.003" effort="5" velocity="0.1"/><dynamics friction="2.0"/></joint>

  <link name="button_1">
    <inertial><origin xyz="-0.002 0 0"/><mass value="0.01"/><inertia ixx="3.900e-07" ixy="0" ixz="0" iyy="1.333e-07" iyz="0" izz="2.833e-07"/></inertial>
    <visual><origin xyz="-0.002 0 0"/><geometry><box size="0.004 0.018 0.012"/></geometry><material name="button_red"/></visual>
    <collision><origin xyz="-0.002 0 0"/><geometry><box size="0.004 0.018 0.012"/></geometry></collision>
  </link>
  <joint name="button_1_joint" type="prismatic"><parent link="panel"/><child link="button_1"/><origin xyz="-0.18875 -0.022 0.34536" rpy="0 0.35 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.003" effort="5" velocity="0.1"/><dynamics friction="2.0"/></joint>

  <!-- Baking tray on a rack inside the cavity. -->
  <link name="tray">
    <inertial><origin xyz="0 0 0"/><mass value="0.4"/><inertia ixx="4.323e-03" ixy="0" ixz="0" iyy="2.617e-03" iyz="0" izz="6.933e-03"/></inertial>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.28 0.36 0.006"/></geometry><material name="tray"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.28 0.36 0.006"/></geometry></collision>
    <visual><origin xyz="0.137 0 0.008"/><geometry><box size="0.006 0.36 0.016"/></geometry><material name="tray"/></visual>
    <collision><origin xyz="0.137 0 0.008"/><geometry><box size="0.006 0.36 0.016"/></geometry></collision>
    <visual><origin xyz="0 0.177 0.008"/><geometry><box size="0.28 0.006 0.016"/></geometry><material name="tray"/></visual>
    <collision><origin xyz="0 0.177 0.008"/><geometry><box size="0.28 0.006 0.016"/></geometry></collision>
    <visual><origin xyz="-0.137 0 0.008"/><geometry><box size="0.006 0.36 0.016"/></geometry><material name="tray"/></visual>
    <collision><origin xyz="-0.137 0 0.008"/><geometry><box size="0.006 0.36 0.016"/></geometry></collision>
    <visual><origin xyz="0 -0.177 0.008"/><geometry><box size="0.28 0.006 0.016"/></geometry><material name="tray"/></visual>
    <collision><origin xyz="0 -0.177 0.008"/><geometry><box size="0.28 0.006 0.016"/></geometry></collision>
  </link>
  <joint name="tray_mount" type="fixed"><parent link="body"/><child link="tray"/><origin xyz="0 0 0.185"/></joint>

  <!-- Door: link frame on the hinge axis at the bottom of the door's inner face. -->
  <link name="door">
    <inertial><origin xyz="-0.0125 0 0.095"/><mass value="0.9"/><inertia ixx="1.471e-02" ixy="0" ixz="0" iyy="2.754e-03" iyz="0" izz="1.205e-02"/></inertial>
    <visual><origin xyz="-0.0125 0 0.095"/><geometry><box size="0.025 0.4 0.19"/></geometry><material name="door"/></visual>
    <collision><origin xyz="-0.0125 0 0.095"/><geometry><box size="0.025 0.4 0.19"/></geometry></collision>
    <visual><origin xyz="-0.0255 0 0.012"/><geometry><box size="0.001 0.38 0.012"/></geometry><material name="steel_dark"/></visual>
  </link>
  <joint name="door_hinge" type="revolute"><parent link="body"/><child link="door"/><origin xyz="-0.18 0 0.14"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.6" effort="5" velocity="3"/><dynamics damping="0.05" friction="2.0"/></joint>

  <link name="window">
    <inertial><origin xyz="0 0 0"/><mass value="0.25"/><inertia ixx="2.063e-03" ixy="0" ixz="0" iyy="1.882e-04" iyz="0" izz="1.875e-03"/></inertial>
    <visual><origin xyz="-0.0015 0 0"/><geometry><box size="0.003 0.3 0.095"/></geometry><material name="glass"/></visual>
  </link>
  <joint name="window_mount" type="fixed"><parent link="door"/><child link="window"/><origin xyz="-0.025 0 0.085"/></joint>

  <!-- Handle: link frame at the centre of the bar (14 mm, 20 cm long), 80 mm off the door on
       two posts. -->
  <link name="handle">
    <inertial><origin xyz="0.01 0 0"/><mass value="0.15"/><inertia ixx="5.032e-04" ixy="0" ixz="0" iyy="1.445e-05" iyz="0" izz="5.112e-04"/></inertial>
    <visual><origin xyz="0 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.007" length="0.2"/></geometry><material name="handle"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.014 0.2 0.014"/></geometry></collision>
    <visual><origin xyz="0.04 0.085 0"/><geometry><box size="0.08 0.014 0.014"/></geometry><material name="handle"/></visual>
    <collision><origin xyz="0.04 0.085 0"/><geometry><box size="0.08 0.014 0.014"/></geometry></collision>
    <visual><origin xyz="0.04 -0.085 0"/><geometry><box size="0.08 0.014 0.014"/></geometry><material name="handle"/></visual>
    <collision><origin xyz="0.04 -0.085 0"/><geometry><box size="0.08 0.014 0.014"/></geometry></collision>
  </link>
  <joint name="handle_mount" type="fixed"><parent link="door"/><child link="handle"/><origin xyz="-0.105 0 0.16"/></joint>
</robot>
