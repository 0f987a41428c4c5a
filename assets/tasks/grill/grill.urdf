<?xml version="1.0"?>
<!-- A tabletop box grill for the open_grill / close_grill tasks (GoS paper, after RLBench).

     Frame of the root link `body`: origin at the bottom centre on the table, x towards the
     front (the handle side), y to the left, z up. Outline 0.30 deep (x) x 0.40 wide (y); the
     bowl rim is 0.24 above the table, the closed lid reaches 0.33.

     The lid hinges at the back top edge of the bowl (joint `lid_hinge`, axis -y so that a
     positive angle raises the front): 0 = closed .. 1.75 rad. The world runs the grill with
     motors disabled, so the joint's <dynamics friction> (3 Nm) acts as dry friction: it holds
     the lid (at most ~2.2 Nm of gravity torque) wherever it is left, while the Panda moves it
     with ~15 N at the handle. Every visible piece is its own link so that the segmentation
     names it: grill/body, grill/lid, grill/handle, grill/thermometer, grill/grate,
     grill/shelf, grill/leg_0 .. grill/leg_3.

     Task geometry the experts rely on (scenes/tasks/grill_common.h mirrors it): the handle
     frame sits on the lid's front face at mid-height (0.30, 0, 0.035 in the lid frame), x out
     of the face; the bar (0.015 thick, 0.11 wide) is centred 0.055 in front of the face. -->
<robot name="grill">
  <material name="bowl"><color rgba="0.10 0.10 0.11 1"/></material>
  <material name="lid"><color rgba="0.62 0.10 0.08 1"/></material>
  <material name="steel"><color rgba="0.62 0.63 0.65 1"/></material>
  <material name="leg"><color rgba="0.30 0.30 0.32 1"/></material>
  <material name="wood"><color rgba="0.62 0.44 0.26 1"/></material>
  <material name="dial"><color rgba="0.92 0.92 0.88 1"/></material>

  <!-- The bowl: an open box 0.30 x 0.40, from 0.13 to 0.24 above the table, with the hinge
       knuckles at the back. -->
  <link name="body">
    <inertial><origin xyz="0 0 0.17"/><mass value="4.0"/><inertia ixx="0.060" ixy="0" ixz="0" iyy="0.034" iyz="0" izz="0.083"/></inertial>
    <visual><origin xyz="0 0 0.135"/><geometry><box size="0.30 0.40 0.01"/></geometry><material name="bowl"/></visual>
    <visual><origin xyz="0.145 0 0.185"/><geometry><box size="0.01 0.40 0.11"/></geometry><material name="bowl"/></visual>
    <visual><origin xyz="-0.145 0 0.185"/><geometry><box size="0.01 0.40 0.11"/></geometry><material name="bowl"/></visual>
    <visual><origin xyz="0 0.195 0.185"/><geometry><box size="0.28 0.01 0.11"/></geometry><material name="bowl"/></visual>
    <visual><origin xyz="0 -0.195 0.185"/><geometry><box size="0.28 0.01 0.11"/></geometry><material name="bowl"/></visual>
    <visual><origin xyz="-0.152 0.14 0.24" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.008" length="0.05"/></geometry><material name="bowl"/></visual>
    <visual><origin xyz="-0.152 -0.14 0.24" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.008" length="0.05"/></geometry><material name="bowl"/></visual>
    <collision><origin xyz="0 0 0.135"/><geometry><box size="0.30 0.40 0.01"/></geometry></collision>
    <collision><origin xyz="0.145 0 0.185"/><geometry><box size="0.01 0.40 0.11"/></geometry></collision>
    <collision><origin xyz="-0.145 0 0.185"/><geometry><box size="0.01 0.40 0.11"/></geometry></collision>
    <collision><origin xyz="0 0.195 0.185"/><geometry><box size="0.28 0.01 0.11"/></geometry></collision>
    <collision><origin xyz="0 -0.195 0.185"/><geometry><box size="0.28 0.01 0.11"/></geometry></collision>
  </link>

  <!-- Legs: steel tubes from the table to the bowl's bottom. -->
  <link name="leg_0">
    <inertial><mass value="0.2"/><inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.00002"/></inertial>
    <visual><geometry><cylinder radius="0.012" length="0.13"/></geometry><material name="leg"/></visual>
    <collision><geometry><cylinder radius="0.012" length="0.13"/></geometry></collision>
  </link>
  <link name="leg_1">
    <inertial><mass value="0.2"/><inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.00002"/></inertial>
    <visual><geometry><cylinder radius="0.012" length="0.13"/></geometry><material name="leg"/></visual>
    <collision><geometry><cylinder radius="0.012" length="0.13"/></geometry></collision>
  </link>
  <link name="leg_2">
    <inertial><mass value="0.2"/><inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.00002"/></inertial>
    <visual><geometry><cylinder radius="0.012" length="0.13"/></geometry><material name="leg"/></visual>
    <collision><geometry><cylinder radius="0.012" length="0.13"/></geometry></collision>
  </link>
  <link name="leg_3">
    <inertial><mass value="0.2"/><inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.00002"/></inertial>
    <visual><geometry><cylinder radius="0.012" length="0.13"/></geometry><material name="leg"/></visual>
    <collision><geometry><cylinder radius="0.012" length="0.13"/></geometry></collision>
  </link>
  <joint name="leg_0_mount" type="fixed"><parent link="body"/><child link="leg_0"/><origin xyz="0.115 0.165 0.065"/></joint>
  <joint name="leg_1_mount" type="fixed"><parent link="body"/><child link="leg_1"/><origin xyz="0.115 -0.165 0.065"/></joint>
  <joint name="leg_2_mount" type="fixed"><parent link="body"/><child link="leg_2"/><origin xyz="-0.115 0.165 0.065"/></joint>
  <joint name="leg_3_mount" type="fixed"><parent link="body"/><child link="leg_3"/><origin xyz="-0.115 -0.165 0.065"/></joint>

  <!-- Cooking grate inside the bowl, just below the rim: bars along x on two cross bars. -->
  <link name="grate">
    <inertial><mass value="0.5"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.009"/></inertial>
    <visual><origin xyz="0 -0.15 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 -0.10 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 -0.05 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 0.05 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 0.10 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0 0.15 0"/><geometry><box size="0.27 0.008 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.08 0 -0.006"/><geometry><box size="0.008 0.37 0.006"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="-0.08 0 -0.006"/><geometry><box size="0.008 0.37 0.006"/></geometry><material name="steel"/></visual>
    <collision><geometry><box size="0.27 0.37 0.006"/></geometry></collision>
  </link>
  <joint name="grate_mount" type="fixed"><parent link="body"/><child link="grate"/><origin xyz="0 0 0.215"/></joint>

  <!-- Side shelf on the left: a wooden board on a steel bracket. -->
  <link name="shelf">
    <inertial><origin xyz="0 0.075 -0.01"/><mass value="0.8"/><inertia ixx="0.0014" ixy="0" ixz="0" iyy="0.0034" iyz="0" izz="0.0046"/></inertial>
    <visual><origin xyz="0 0.075 0"/><geometry><box size="0.22 0.14 0.012"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0.08 0.06 -0.03" rpy="-0.6 0 0"/><geometry><box size="0.01 0.01 0.12"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.08 0.06 -0.03" rpy="-0.6 0 0"/><geometry><box size="0.01 0.01 0.12"/></geometry><material name="leg"/></visual>
    <collision><origin xyz="0 0.075 0"/><geometry><box size="0.22 0.14 0.012"/></geometry></collision>
  </link>
  <joint name="shelf_mount" type="fixed"><parent link="body"/><child link="shelf"/><origin xyz="0 0.20 0.224"/></joint>

  <!-- The lid: a cover 0.30 x 0.40 x 0.07 (top plate, four skirts) with a raised crown. Its
       frame is on the hinge line; at 0 it rests on the rim. -->
  <link name="lid">
    <inertial><origin xyz="0.15 0 0.055"/><mass value="1.2"/><inertia ixx="0.0165" ixy="0" ixz="0" iyy="0.0095" iyz="0" izz="0.025"/></inertial>
    <visual><origin xyz="0.15 0 0.065"/><geometry><box size="0.30 0.40 0.01"/></geometry><material name="lid"/></visual>
    <visual><origin xyz="0.15 0 0.08"/><geometry><box size="0.24 0.34 0.02"/></geometry><material name="lid"/></visual>
    <visual><origin xyz="0.295 0 0.035"/><geometry><box size="0.01 0.40 0.06"/></geometry><material name="lid"/></visual>
    <visual><origin xyz="0.005 0 0.035"/><geometry><box size="0.01 0.40 0.06"/></geometry><material name="lid"/></visual>
    <visual><origin xyz="0.15 0.195 0.035"/><geometry><box size="0.28 0.01 0.06"/></geometry><material name="lid"/></visual>
    <visual><origin xyz="0.15 -0.195 0.035"/><geometry><box size="0.28 0.01 0.06"/></geometry><material name="lid"/></visual>
    <collision><origin xyz="0.15 0 0.065"/><geometry><box size="0.30 0.40 0.01"/></geometry></collision>
    <collision><origin xyz="0.15 0 0.08"/><geometry><box size="0.24 0.34 0.02"/></geometry></collision>
    <collision><origin xyz="0.295 0 0.035"/><geometry><box size="0.01 0.40 0.06"/></geometry></collision>
    <collision><origin xyz="0.005 0 0.035"/><geometry><box size="0.01 0.40 0.06"/></geometry></collision>
    <collision><origin xyz="0.15 0.195 0.035"/><geometry><box size="0.28 0.01 0.06"/></geometry></collision>
    <collision><origin xyz="0.15 -0.195 0.035"/><geometry><box size="0.28 0.01 0.06"/></geometry></collision>
  </link>
  <joint name="lid_hinge" type="revolute">
    <parent link="body"/><child link="lid"/><origin xyz="-0.15 0 0.24"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="1.75" effort="50" velocity="2"/>
    <dynamics damping="0.1" friction="3.0"/>
  </joint>

  <!-- Handle on the lid's front face: two stand-offs and a wooden bar 0.055 out. Frame on the
       face, x out of it. -->
  <link name="handle">
    <inertial><origin xyz="0.04 0 0"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.0001"/></inertial>
    <visual><origin xyz="0.055 0 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.0075" length="0.11"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="0.026 0.045 0"/><geometry><box size="0.052 0.012 0.012"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.026 -0.045 0"/><geometry><box size="0.052 0.012 0.012"/></geometry><material name="steel"/></visual>
    <collision><origin xyz="0.055 0 0"/><geometry><box size="0.015 0.11 0.015"/></geometry></collision>
    <collision><origin xyz="0.026 0.045 0"/><geometry><box size="0.052 0.012 0.012"/></geometry></collision>
    <collision><origin xyz="0.026 -0.045 0"/><geometry><box size="0.052 0.012 0.012"/></geometry></collision>
  </link>
  <joint name="handle_mount" type="fixed"><parent link="lid"/><child link="handle"/><origin xyz="0.30 0 0.035"/></joint>

  <!-- Lid thermometer: a dial on the crown. -->
  <link name="thermometer">
    <inertial><mass value="0.03"/><inertia ixx="0.000005" ixy="0" ixz="0" iyy="0.000005" iyz="0" izz="0.000009"/></inertial>
    <visual><geometry><cylinder radius="0.025" length="0.01"/></geometry><material name="dial"/></visual>
    <visual><origin xyz="0.008 0 0.006"/><geometry><box size="0.018 0.003 0.002"/></geometry><material name="bowl"/></visual>
    <collision><geometry><cylinder radius="0.025" length="0.01"/></geometry></collision>
  </link>
  <joint name="thermometer_mount" type="fixed"><parent link="lid"/><child link="thermometer"/><origin xyz="0.19 0 0.095"/></joint>
</robot>
