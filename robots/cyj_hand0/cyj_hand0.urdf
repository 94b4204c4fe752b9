<?xml version="1.0"?>
<!-- Generated from robots/cyj_hand0/hand.toml by `python -m cyjplan.tendons.generate`. Do not edit. -->
<robot name="cyj_hand0">
  <link name="palm">
    <inertial>
      <origin xyz="0.044 -0.002 -0.001" rpy="0 0 0"/>
      <mass value="0.171"/>
      <inertia ixx="8.557125e-05" ixy="0" ixz="0" iyy="9.423525e-05" iyz="0" izz="0.00016473"/>
    </inertial>
    <visual><origin xyz="0.044 -0.002 -0.001" rpy="0 0 0"/><geometry><box size="0.078 0.074 0.023"/></geometry></visual>
    <collision><origin xyz="0.044 -0.002 -0.001" rpy="0 0 0"/><geometry><box size="0.078 0.074 0.023"/></geometry></collision>
  </link>
  <link name="palm_center"/>
  <joint name="palm_center_fixed" type="fixed">
    <parent link="palm"/><child link="palm_center"/><origin xyz="0.055 -0.002 -0.0125" rpy="0 0 0"/>
  </joint>
  <link name="palm_proximal"/>
  <joint name="palm_proximal_fixed" type="fixed">
    <parent link="palm"/><child link="palm_proximal"/><origin xyz="0.022 -0.002 -0.0125" rpy="0 0 0"/>
  </joint>
  <link name="palm_radial"/>
  <joint name="palm_radial_fixed" type="fixed">
    <parent link="palm"/><child link="palm_radial"/><origin xyz="0.055 0.022 -0.0125" rpy="0 0 0"/>
  </joint>
  <link name="palm_ulnar"/>
  <joint name="palm_ulnar_fixed" type="fixed">
    <parent link="palm"/><child link="palm_ulnar"/><origin xyz="0.055 -0.028 -0.0125" rpy="0 0 0"/>
  </joint>
  <link name="palm_distal"/>
  <joint name="palm_distal_fixed" type="fixed">
    <parent link="palm"/><child link="palm_distal"/><origin xyz="0.074 -0.002 -0.0125" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_10"/>
  <joint name="kapandji_10_fixed" type="fixed">
    <parent link="palm"/><child link="kapandji_10"/><origin xyz="0.0733 -0.0291 -0.0125" rpy="0 0 0"/>
  </joint>
  <link name="thumb_abduction">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="8e-08" ixy="0" ixz="0" iyy="8e-08" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <link name="thumb_flexion">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="8e-08" ixy="0" ixz="0" iyy="8e-08" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <link name="thumb_metacarpal">
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.024"/>
      <inertia ixx="1.06032e-06" ixy="0" ixz="0" iyy="6.53624e-06" iyz="0" izz="6.53624e-06"/>
    </inertial>
    <visual><origin xyz="0.022 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0094" length="0.036"/></geometry></visual>
    <collision><origin xyz="0.022 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0094" length="0.036"/></geometry></collision>
    <visual><origin xyz="0.004 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0094"/></geometry></visual>
    <collision><origin xyz="0.004 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0094"/></geometry></collision>
    <visual><origin xyz="0.04 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0094"/></geometry></visual>
    <collision><origin xyz="0.04 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0094"/></geometry></collision>
  </link>
  <link name="thumb_metacarpal_pad"/>
  <joint name="thumb_metacarpal_pad_fixed" type="fixed">
    <parent link="thumb_metacarpal"/><child link="thumb_metacarpal_pad"/><origin xyz="0.022 0 -0.0094" rpy="0 0 0"/>
  </joint>
  <link name="thumb_proximal">
    <inertial>
      <origin xyz="0.0158 0 0" rpy="0 0 0"/>
      <mass value="0.014"/>
      <inertia ixx="4.48e-07" ixy="0" ixz="0" iyy="2.86738667e-06" iyz="0" izz="2.86738667e-06"/>
    </inertial>
    <visual><origin xyz="0.0158 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.008" length="0.0316"/></geometry></visual>
    <collision><origin xyz="0.0158 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.008" length="0.0316"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.008"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
    <visual><origin xyz="0.0316 0 0" rpy="0 0 0"/><geometry><sphere radius="0.008"/></geometry></visual>
    <collision><origin xyz="0.0316 0 0" rpy="0 0 0"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <link name="thumb_proximal_pad"/>
  <joint name="thumb_proximal_pad_fixed" type="fixed">
    <parent link="thumb_proximal"/><child link="thumb_proximal_pad"/><origin xyz="0.0158 0 -0.008" rpy="0 0 0"/>
  </joint>
  <link name="thumb_distal">
    <inertial>
      <origin xyz="0.00905 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.8125e-07" ixy="0" ixz="0" iyy="1.05363333e-06" iyz="0" izz="1.05363333e-06"/>
    </inertial>
    <visual><origin xyz="0.00905 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0075" length="0.0181"/></geometry></visual>
    <collision><origin xyz="0.00905 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0075" length="0.0181"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0075"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0075"/></geometry></collision>
    <visual><origin xyz="0.0181 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0075"/></geometry></visual>
    <collision><origin xyz="0.0181 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0075"/></geometry></collision>
  </link>
  <link name="thumb_tip"/>
  <joint name="thumb_tip_fixed" type="fixed">
    <parent link="thumb_distal"/><child link="thumb_tip"/><origin xyz="0.0256 0 0" rpy="0 0 0"/>
  </joint>
  <link name="thumb_distal_pad"/>
  <joint name="thumb_distal_pad_fixed" type="fixed">
    <parent link="thumb_distal"/><child link="thumb_distal_pad"/><origin xyz="0.0181 0 -0.0075" rpy="0 0 0"/>
  </joint>
  <link name="index_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>
  <link name="index_proximal">
    <inertial>
      <origin xyz="0.0235 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="5.78e-07" ixy="0" ixz="0" iyy="5.75033333e-06" iyz="0" izz="5.75033333e-06"/>
    </inertial>
    <visual><origin xyz="0.0235 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.047"/></geometry></visual>
    <collision><origin xyz="0.0235 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.047"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
    <visual><origin xyz="0.047 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0.047 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
  </link>
  <link name="index_proximal_pad"/>
  <joint name="index_proximal_pad_fixed" type="fixed">
    <parent link="index_proximal"/><child link="index_proximal_pad"/><origin xyz="0.0235 0 -0.0085" rpy="0 0 0"/>
  </joint>
  <link name="index_proximal_radial"/>
  <joint name="index_proximal_radial_fixed" type="fixed">
    <parent link="index_proximal"/><child link="index_proximal_radial"/><origin xyz="0.0235 0.0085 0" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_1"/>
  <joint name="kapandji_1_fixed" type="fixed">
    <parent link="index_proximal"/><child link="kapandji_1"/><origin xyz="0.0235 0.0085 0" rpy="0 0 0"/>
  </joint>
  <link name="index_middle">
    <inertial>
      <origin xyz="0.0145 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="3.003125e-07" ixy="0" ixz="0" iyy="1.80036458e-06" iyz="0" izz="1.80036458e-06"/>
    </inertial>
    <visual><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></visual>
    <collision><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
    <visual><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
  </link>
  <link name="index_middle_pad"/>
  <joint name="index_middle_pad_fixed" type="fixed">
    <parent link="index_middle"/><child link="index_middle_pad"/><origin xyz="0.0145 0 -0.00775" rpy="0 0 0"/>
  </joint>
  <link name="index_middle_radial"/>
  <joint name="index_middle_radial_fixed" type="fixed">
    <parent link="index_middle"/><child link="index_middle_radial"/><origin xyz="0.0145 0.00775 0" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_2"/>
  <joint name="kapandji_2_fixed" type="fixed">
    <parent link="index_middle"/><child link="kapandji_2"/><origin xyz="0.0145 0.00775 0" rpy="0 0 0"/>
  </joint>
  <link name="index_distal">
    <inertial>
      <origin xyz="0.00825 0 0" rpy="0 0 0"/>
      <mass value="0.007"/>
      <inertia ixx="1.715e-07" ixy="0" ixz="0" iyy="6.28395833e-07" iyz="0" izz="6.28395833e-07"/>
    </inertial>
    <visual><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></visual>
    <collision><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
    <visual><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <link name="index_distal_pad"/>
  <joint name="index_distal_pad_fixed" type="fixed">
    <parent link="index_distal"/><child link="index_distal_pad"/><origin xyz="0.01175 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="index_distal_radial"/>
  <joint name="index_distal_radial_fixed" type="fixed">
    <parent link="index_distal"/><child link="index_distal_radial"/><origin xyz="0.01175 0.007 0" rpy="0 0 0"/>
  </joint>
  <link name="index_tip"/>
  <joint name="index_tip_fixed" type="fixed">
    <parent link="index_distal"/><child link="index_tip"/><origin xyz="0.0235 0 0" rpy="0 0 0"/>
  </joint>
  <link name="index_tip_pad"/>
  <joint name="index_tip_pad_fixed" type="fixed">
    <parent link="index_distal"/><child link="index_tip_pad"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_3"/>
  <joint name="kapandji_3_fixed" type="fixed">
    <parent link="index_distal"/><child link="kapandji_3"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="middle_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>
  <link name="middle_proximal">
    <inertial>
      <origin xyz="0.0235 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="5.78e-07" ixy="0" ixz="0" iyy="5.75033333e-06" iyz="0" izz="5.75033333e-06"/>
    </inertial>
    <visual><origin xyz="0.0235 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.047"/></geometry></visual>
    <collision><origin xyz="0.0235 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.047"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
    <visual><origin xyz="0.047 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0.047 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
  </link>
  <link name="middle_proximal_pad"/>
  <joint name="middle_proximal_pad_fixed" type="fixed">
    <parent link="middle_proximal"/><child link="middle_proximal_pad"/><origin xyz="0.0235 0 -0.0085" rpy="0 0 0"/>
  </joint>
  <link name="middle_proximal_radial"/>
  <joint name="middle_proximal_radial_fixed" type="fixed">
    <parent link="middle_proximal"/><child link="middle_proximal_radial"/><origin xyz="0.0235 0.0085 0" rpy="0 0 0"/>
  </joint>
  <link name="middle_middle">
    <inertial>
      <origin xyz="0.0145 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="3.003125e-07" ixy="0" ixz="0" iyy="1.80036458e-06" iyz="0" izz="1.80036458e-06"/>
    </inertial>
    <visual><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></visual>
    <collision><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
    <visual><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
  </link>
  <link name="middle_middle_pad"/>
  <joint name="middle_middle_pad_fixed" type="fixed">
    <parent link="middle_middle"/><child link="middle_middle_pad"/><origin xyz="0.0145 0 -0.00775" rpy="0 0 0"/>
  </joint>
  <link name="middle_middle_radial"/>
  <joint name="middle_middle_radial_fixed" type="fixed">
    <parent link="middle_middle"/><child link="middle_middle_radial"/><origin xyz="0.0145 0.00775 0" rpy="0 0 0"/>
  </joint>
  <link name="middle_distal">
    <inertial>
      <origin xyz="0.00825 0 0" rpy="0 0 0"/>
      <mass value="0.007"/>
      <inertia ixx="1.715e-07" ixy="0" ixz="0" iyy="6.28395833e-07" iyz="0" izz="6.28395833e-07"/>
    </inertial>
    <visual><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></visual>
    <collision><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
    <visual><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <link name="middle_distal_pad"/>
  <joint name="middle_distal_pad_fixed" type="fixed">
    <parent link="middle_distal"/><child link="middle_distal_pad"/><origin xyz="0.01175 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="middle_distal_radial"/>
  <joint name="middle_distal_radial_fixed" type="fixed">
    <parent link="middle_distal"/><child link="middle_distal_radial"/><origin xyz="0.01175 0.007 0" rpy="0 0 0"/>
  </joint>
  <link name="middle_tip"/>
  <joint name="middle_tip_fixed" type="fixed">
    <parent link="middle_distal"/><child link="middle_tip"/><origin xyz="0.0235 0 0" rpy="0 0 0"/>
  </joint>
  <link name="middle_tip_pad"/>
  <joint name="middle_tip_pad_fixed" type="fixed">
    <parent link="middle_distal"/><child link="middle_tip_pad"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_4"/>
  <joint name="kapandji_4_fixed" type="fixed">
    <parent link="middle_distal"/><child link="kapandji_4"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="ring_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>
  <link name="ring_proximal">
    <inertial>
      <origin xyz="0.0235 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="5.78e-07" ixy="0" ixz="0" iyy="5.75033333e-06" iyz="0" izz="5.75033333e-06"/>
    </inertial>
    <visual><origin xyz="0.0235 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.047"/></geometry></visual>
    <collision><origin xyz="0.0235 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.047"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
    <visual><origin xyz="0.047 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0.047 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
  </link>
  <link name="ring_proximal_pad"/>
  <joint name="ring_proximal_pad_fixed" type="fixed">
    <parent link="ring_proximal"/><child link="ring_proximal_pad"/><origin xyz="0.0235 0 -0.0085" rpy="0 0 0"/>
  </joint>
  <link name="ring_proximal_radial"/>
  <joint name="ring_proximal_radial_fixed" type="fixed">
    <parent link="ring_proximal"/><child link="ring_proximal_radial"/><origin xyz="0.0235 0.0085 0" rpy="0 0 0"/>
  </joint>
  <link name="ring_middle">
    <inertial>
      <origin xyz="0.0145 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="3.003125e-07" ixy="0" ixz="0" iyy="1.80036458e-06" iyz="0" izz="1.80036458e-06"/>
    </inertial>
    <visual><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></visual>
    <collision><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
    <visual><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
  </link>
  <link name="ring_middle_pad"/>
  <joint name="ring_middle_pad_fixed" type="fixed">
    <parent link="ring_middle"/><child link="ring_middle_pad"/><origin xyz="0.0145 0 -0.00775" rpy="0 0 0"/>
  </joint>
  <link name="ring_middle_radial"/>
  <joint name="ring_middle_radial_fixed" type="fixed">
    <parent link="ring_middle"/><child link="ring_middle_radial"/><origin xyz="0.0145 0.00775 0" rpy="0 0 0"/>
  </joint>
  <link name="ring_distal">
    <inertial>
      <origin xyz="0.00825 0 0" rpy="0 0 0"/>
      <mass value="0.007"/>
      <inertia ixx="1.715e-07" ixy="0" ixz="0" iyy="6.28395833e-07" iyz="0" izz="6.28395833e-07"/>
    </inertial>
    <visual><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></visual>
    <collision><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
    <visual><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <link name="ring_distal_pad"/>
  <joint name="ring_distal_pad_fixed" type="fixed">
    <parent link="ring_distal"/><child link="ring_distal_pad"/><origin xyz="0.01175 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="ring_distal_radial"/>
  <joint name="ring_distal_radial_fixed" type="fixed">
    <parent link="ring_distal"/><child link="ring_distal_radial"/><origin xyz="0.01175 0.007 0" rpy="0 0 0"/>
  </joint>
  <link name="ring_tip"/>
  <joint name="ring_tip_fixed" type="fixed">
    <parent link="ring_distal"/><child link="ring_tip"/><origin xyz="0.0235 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ring_tip_pad"/>
  <joint name="ring_tip_pad_fixed" type="fixed">
    <parent link="ring_distal"/><child link="ring_tip_pad"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_5"/>
  <joint name="kapandji_5_fixed" type="fixed">
    <parent link="ring_distal"/><child link="kapandji_5"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="little_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.004"/>
      <inertia ixx="4e-08" ixy="0" ixz="0" iyy="4e-08" iyz="0" izz="4e-08"/>
    </inertial>
  </link>
  <link name="little_proximal">
    <inertial>
      <origin xyz="0.019 0 0" rpy="0 0 0"/>
      <mass value="0.013"/>
      <inertia ixx="4.69625e-07" ixy="0" ixz="0" iyy="3.51189583e-06" iyz="0" izz="3.51189583e-06"/>
    </inertial>
    <visual><origin xyz="0.019 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.038"/></geometry></visual>
    <collision><origin xyz="0.019 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.0085" length="0.038"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
    <visual><origin xyz="0.038 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></visual>
    <collision><origin xyz="0.038 0 0" rpy="0 0 0"/><geometry><sphere radius="0.0085"/></geometry></collision>
  </link>
  <link name="little_proximal_pad"/>
  <joint name="little_proximal_pad_fixed" type="fixed">
    <parent link="little_proximal"/><child link="little_proximal_pad"/><origin xyz="0.019 0 -0.0085" rpy="0 0 0"/>
  </joint>
  <link name="little_proximal_radial"/>
  <joint name="little_proximal_radial_fixed" type="fixed">
    <parent link="little_proximal"/><child link="little_proximal_radial"/><origin xyz="0.019 0.0085 0" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_9"/>
  <joint name="kapandji_9_fixed" type="fixed">
    <parent link="little_proximal"/><child link="kapandji_9"/><origin xyz="0.0057 0 -0.0085" rpy="0 0 0"/>
  </joint>
  <link name="little_middle">
    <inertial>
      <origin xyz="0.0145 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="3.003125e-07" ixy="0" ixz="0" iyy="1.80036458e-06" iyz="0" izz="1.80036458e-06"/>
    </inertial>
    <visual><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></visual>
    <collision><origin xyz="0.0145 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.00775" length="0.029"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
    <visual><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></visual>
    <collision><origin xyz="0.029 0 0" rpy="0 0 0"/><geometry><sphere radius="0.00775"/></geometry></collision>
  </link>
  <link name="little_middle_pad"/>
  <joint name="little_middle_pad_fixed" type="fixed">
    <parent link="little_middle"/><child link="little_middle_pad"/><origin xyz="0.0145 0 -0.00775" rpy="0 0 0"/>
  </joint>
  <link name="little_middle_radial"/>
  <joint name="little_middle_radial_fixed" type="fixed">
    <parent link="little_middle"/><child link="little_middle_radial"/><origin xyz="0.0145 0.00775 0" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_8"/>
  <joint name="kapandji_8_fixed" type="fixed">
    <parent link="little_middle"/><child link="kapandji_8"/><origin xyz="0 0 -0.00775" rpy="0 0 0"/>
  </joint>
  <link name="little_distal">
    <inertial>
      <origin xyz="0.00825 0 0" rpy="0 0 0"/>
      <mass value="0.007"/>
      <inertia ixx="1.715e-07" ixy="0" ixz="0" iyy="6.28395833e-07" iyz="0" izz="6.28395833e-07"/>
    </inertial>
    <visual><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></visual>
    <collision><origin xyz="0.00825 0 0" rpy="1.57079633 0 1.57079633"/><geometry><cylinder radius="0.007" length="0.0165"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
    <visual><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></visual>
    <collision><origin xyz="0.0165 0 0" rpy="0 0 0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <link name="little_distal_pad"/>
  <joint name="little_distal_pad_fixed" type="fixed">
    <parent link="little_distal"/><child link="little_distal_pad"/><origin xyz="0.01175 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="little_distal_radial"/>
  <joint name="little_distal_radial_fixed" type="fixed">
    <parent link="little_distal"/><child link="little_distal_radial"/><origin xyz="0.01175 0.007 0" rpy="0 0 0"/>
  </joint>
  <link name="little_tip"/>
  <joint name="little_tip_fixed" type="fixed">
    <parent link="little_distal"/><child link="little_tip"/><origin xyz="0.0235 0 0" rpy="0 0 0"/>
  </joint>
  <link name="little_tip_pad"/>
  <joint name="little_tip_pad_fixed" type="fixed">
    <parent link="little_distal"/><child link="little_tip_pad"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_6"/>
  <joint name="kapandji_6_fixed" type="fixed">
    <parent link="little_distal"/><child link="kapandji_6"/><origin xyz="0.0165 0 -0.007" rpy="0 0 0"/>
  </joint>
  <link name="kapandji_7"/>
  <joint name="kapandji_7_fixed" type="fixed">
    <parent link="little_distal"/><child link="kapandji_7"/><origin xyz="0 0 -0.007" rpy="0 0 0"/>
  </joint>
  <joint name="thumb_cmc_abd" type="revolute">
    <parent link="palm"/><child link="thumb_abduction"/>
    <origin xyz="0.0243 0.03 -0.01" rpy="-0.959931089 -0.0733038286 0.558505361"/>
    <axis xyz="-0.59898944 0.0450992049 0.799485905"/>
    <limit lower="0" upper="0.925024504" effort="10" velocity="2"/>
  </joint>
  <joint name="thumb_cmc_flex" type="revolute">
    <parent link="thumb_abduction"/><child link="thumb_flexion"/>
    <origin xyz="0.008 0 0" rpy="0 0 0"/>
    <axis xyz="-0.316806899 0.701015265 0.638913913"/>
    <limit lower="0" upper="1.8675023" effort="10" velocity="2"/>
  </joint>
  <joint name="thumb_cmc_rot" type="revolute">
    <parent link="thumb_flexion"/><child link="thumb_metacarpal"/>
    <origin xyz="0.006 0 0" rpy="-0.53756141 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.698131701" upper="0.645771823" effort="10" velocity="2"/>
  </joint>
  <joint name="thumb_mcp" type="revolute">
    <parent link="thumb_metacarpal"/><child link="thumb_proximal"/>
    <origin xyz="0.044 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.30899694" effort="10" velocity="2"/>
  </joint>
  <joint name="thumb_ip" type="revolute">
    <parent link="thumb_proximal"/><child link="thumb_distal"/>
    <origin xyz="0.0316 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
  </joint>
  <joint name="index_mcp_abd" type="revolute">
    <parent link="palm"/><child link="index_knuckle"/>
    <origin xyz="0.09 0.027 -0.001" rpy="0.104719755 0 0.0872664626"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799388" upper="0.261799388" effort="10" velocity="2"/>
  </joint>
  <joint name="index_mcp" type="revolute">
    <parent link="index_knuckle"/><child link="index_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
  </joint>
  <joint name="index_pip" type="revolute">
    <parent link="index_proximal"/><child link="index_middle"/>
    <origin xyz="0.047 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.91986218" effort="10" velocity="2"/>
  </joint>
  <joint name="index_dip" type="revolute">
    <parent link="index_middle"/><child link="index_distal"/>
    <origin xyz="0.029 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
    <mimic joint="index_pip" multiplier="0.6667"/>
  </joint>
  <joint name="middle_mcp_abd" type="revolute">
    <parent link="palm"/><child link="middle_knuckle"/>
    <origin xyz="0.093 0.008 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799388" upper="0.261799388" effort="10" velocity="2"/>
  </joint>
  <joint name="middle_mcp" type="revolute">
    <parent link="middle_knuckle"/><child link="middle_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
  </joint>
  <joint name="middle_pip" type="revolute">
    <parent link="middle_proximal"/><child link="middle_middle"/>
    <origin xyz="0.047 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.91986218" effort="10" velocity="2"/>
  </joint>
  <joint name="middle_dip" type="revolute">
    <parent link="middle_middle"/><child link="middle_distal"/>
    <origin xyz="0.029 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
    <mimic joint="middle_pip" multiplier="0.6667"/>
  </joint>
  <joint name="ring_mcp_abd" type="revolute">
    <parent link="palm"/><child link="ring_knuckle"/>
    <origin xyz="0.089 -0.011 -0.0015" rpy="0.020943951 0 -0.0523598776"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799388" upper="0.261799388" effort="10" velocity="2"/>
  </joint>
  <joint name="ring_mcp" type="revolute">
    <parent link="ring_knuckle"/><child link="ring_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
  </joint>
  <joint name="ring_pip" type="revolute">
    <parent link="ring_proximal"/><child link="ring_middle"/>
    <origin xyz="0.047 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.91986218" effort="10" velocity="2"/>
  </joint>
  <joint name="ring_dip" type="revolute">
    <parent link="ring_middle"/><child link="ring_distal"/>
    <origin xyz="0.029 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
    <mimic joint="ring_pip" multiplier="0.6667"/>
  </joint>
  <joint name="little_mcp_abd" type="revolute">
    <parent link="palm"/><child link="little_knuckle"/>
    <origin xyz="0.08 -0.029 -0.005" rpy="0 0 -0.0698131701"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.261799388" upper="0.261799388" effort="10" velocity="2"/>
  </joint>
  <joint name="little_mcp" type="revolute">
    <parent link="little_knuckle"/><child link="little_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
  </joint>
  <joint name="little_pip" type="revolute">
    <parent link="little_proximal"/><child link="little_middle"/>
    <origin xyz="0.038 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.91986218" effort="10" velocity="2"/>
  </joint>
  <joint name="little_dip" type="revolute">
    <parent link="little_middle"/><child link="little_distal"/>
    <origin xyz="0.029 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.57079633" effort="10" velocity="2"/>
    <mimic joint="little_pip" multiplier="0.6667"/>
  </joint>
</robot>
