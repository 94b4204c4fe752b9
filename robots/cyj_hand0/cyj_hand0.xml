<!-- Generated from robots/cyj_hand0/hand.toml by `python -m cyjplan.model.generate`. Do not edit. -->
<mujoco model="cyj_hand0">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>
  <default>
    <default class="cyj_hand0">
      <joint damping="0.02" armature="0.0001"/>
      <geom friction="1 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>
      <site size="0.0015" rgba="0.9 0.2 0.2 1" group="4"/>
    </default>
  </default>
  <worldbody>
    <body name="palm" childclass="cyj_hand0">
      <inertial pos="0.044 -0.002 -0.001" mass="0.171" fullinertia="8.557125e-05 9.423525e-05 0.00016473 0 0 0"/>
      <geom name="palm_collision" type="box" pos="0.044 -0.002 -0.001" size="0.039 0.037 0.0115" rgba="0.72 0.74 0.78 1"/>
      <site name="palm_center" pos="0.055 -0.002 -0.0125"/>
      <site name="palm_proximal" pos="0.022 -0.002 -0.0125"/>
      <site name="palm_radial" pos="0.055 0.022 -0.0125"/>
      <site name="palm_ulnar" pos="0.055 -0.028 -0.0125"/>
      <site name="palm_distal" pos="0.074 -0.002 -0.0125"/>
      <site name="kapandji_10" pos="0.07 -0.02 -0.0125"/>
      <body name="thumb_abduction" pos="0.0168 0.0237 -0.0096" quat="0.81423999 -0.531445576 -0.119309501 0.200858362">
        <joint name="thumb_cmc_abd" axis="0.448528808 0.450258804 0.772067949" range="0 0.925024504"/>
        <inertial pos="0 0 0" mass="0.008" fullinertia="8e-08 8e-08 8e-08 0 0 0"/>
        <body name="thumb_flexion" pos="0.008 0 0" quat="1 0 0 0">
          <joint name="thumb_cmc_flex" axis="0.0660429452 0.630469477 -0.773399359" range="0 1.8675023"/>
          <inertial pos="0 0 0" mass="0.008" fullinertia="8e-08 8e-08 8e-08 0 0 0"/>
          <body name="thumb_metacarpal" pos="0.006 0 0" quat="0.991099747 -0.133121339 0 0">
            <joint name="thumb_cmc_rot" axis="1 0 0" range="0 1.24616509"/>
            <inertial pos="0.01875 0 0" mass="0.024" fullinertia="1.0648368e-06 5.2059296e-06 5.2059296e-06 0 0 0"/>
            <geom name="thumb_metacarpal_collision" type="capsule" fromto="0.004 0 0 0.0335 0 0" size="0.00942" rgba="0.80 0.66 0.52 1"/>
            <site name="thumb_metacarpal_pad" pos="0.01875 0 -0.00942"/>
            <body name="thumb_proximal" pos="0.0375 0 0" quat="1 0 0 0">
              <joint name="thumb_mcp" axis="0 1 0" range="0 1.04719755"/>
              <inertial pos="0.0127 0 0" mass="0.014" fullinertia="3.761023e-07 2.06032202e-06 2.06032202e-06 0 0 0"/>
              <geom name="thumb_proximal_collision" type="capsule" fromto="0 0 0 0.0254 0 0" size="0.00733" rgba="0.80 0.66 0.52 1"/>
              <site name="thumb_proximal_pad" pos="0.0127 0 -0.00733"/>
              <body name="thumb_distal" pos="0.0254 0 0" quat="1 0 0 0">
                <joint name="thumb_ip" axis="0 1 0" range="0 1.3962634"/>
                <inertial pos="0.007395 0 0" mass="0.01" fullinertia="2.972205e-07 9.09147e-07 9.09147e-07 0 0 0"/>
                <geom name="thumb_distal_collision" type="capsule" fromto="0 0 0 0.01479 0 0" size="0.00771" rgba="0.80 0.66 0.52 1"/>
                <site name="thumb_tip" pos="0.0225 0 0"/>
                <site name="thumb_distal_pad" pos="0.01179 0 -0.00771"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="index_knuckle" pos="0.09 0.027 -0.001" quat="0.997679061 0.052286144 0.00228286235 0.0435596085">
        <joint name="index_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <body name="index_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="index_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.0235 0 0" mass="0.016" fullinertia="5.78e-07 5.75033333e-06 5.75033333e-06 0 0 0"/>
          <geom name="index_proximal_collision" type="capsule" fromto="0 0 0 0.047 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="index_proximal_pad" pos="0.0235 0 -0.0085"/>
          <site name="index_proximal_radial" pos="0.0235 0.0085 0"/>
          <site name="kapandji_1" pos="0.0235 0.0085 0"/>
          <body name="index_middle" pos="0.047 0 0" quat="1 0 0 0">
            <joint name="index_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="index_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="index_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="index_middle_radial" pos="0.0145 0.00775 0"/>
            <site name="kapandji_2" pos="0.0145 0.00775 0"/>
            <body name="index_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="index_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="index_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="index_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="index_distal_radial" pos="0.01175 0.007 0"/>
              <site name="index_tip" pos="0.0235 0 0"/>
              <site name="index_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_3" pos="0.0165 0 -0.007"/>
            </body>
          </body>
        </body>
      </body>
      <body name="middle_knuckle" pos="0.093 0.008 0" quat="1 0 0 0">
        <joint name="middle_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <body name="middle_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="middle_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.0235 0 0" mass="0.016" fullinertia="5.78e-07 5.75033333e-06 5.75033333e-06 0 0 0"/>
          <geom name="middle_proximal_collision" type="capsule" fromto="0 0 0 0.047 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="middle_proximal_pad" pos="0.0235 0 -0.0085"/>
          <site name="middle_proximal_radial" pos="0.0235 0.0085 0"/>
          <body name="middle_middle" pos="0.047 0 0" quat="1 0 0 0">
            <joint name="middle_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="middle_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="middle_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="middle_middle_radial" pos="0.0145 0.00775 0"/>
            <body name="middle_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="middle_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="middle_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="middle_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="middle_distal_radial" pos="0.01175 0.007 0"/>
              <site name="middle_tip" pos="0.0235 0 0"/>
              <site name="middle_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_4" pos="0.0165 0 -0.007"/>
            </body>
          </body>
        </body>
      </body>
      <body name="ring_knuckle" pos="0.089 -0.011 -0.0015" quat="0.997679061 -0.052286144 0.00228286235 -0.0435596085">
        <joint name="ring_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <body name="ring_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="ring_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.0235 0 0" mass="0.016" fullinertia="5.78e-07 5.75033333e-06 5.75033333e-06 0 0 0"/>
          <geom name="ring_proximal_collision" type="capsule" fromto="0 0 0 0.047 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="ring_proximal_pad" pos="0.0235 0 -0.0085"/>
          <site name="ring_proximal_radial" pos="0.0235 0.0085 0"/>
          <body name="ring_middle" pos="0.047 0 0" quat="1 0 0 0">
            <joint name="ring_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="ring_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="ring_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="ring_middle_radial" pos="0.0145 0.00775 0"/>
            <body name="ring_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="ring_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="ring_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="ring_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="ring_distal_radial" pos="0.01175 0.007 0"/>
              <site name="ring_tip" pos="0.0235 0 0"/>
              <site name="ring_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_5" pos="0.0165 0 -0.007"/>
            </body>
          </body>
        </body>
      </body>
      <body name="little_knuckle" pos="0.08 -0.029 -0.0045" quat="0.990737439 -0.104130701 0.00911025585 -0.0866782945">
        <joint name="little_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <body name="little_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="little_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.019 0 0" mass="0.013" fullinertia="4.69625e-07 3.51189583e-06 3.51189583e-06 0 0 0"/>
          <geom name="little_proximal_collision" type="capsule" fromto="0 0 0 0.038 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="little_proximal_pad" pos="0.019 0 -0.0085"/>
          <site name="little_proximal_radial" pos="0.019 0.0085 0"/>
          <site name="kapandji_9" pos="0.0057 0 -0.0085"/>
          <body name="little_middle" pos="0.038 0 0" quat="1 0 0 0">
            <joint name="little_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="little_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="little_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="little_middle_radial" pos="0.0145 0.00775 0"/>
            <site name="kapandji_8" pos="0 0 -0.00775"/>
            <body name="little_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="little_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="little_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="little_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="little_distal_radial" pos="0.01175 0.007 0"/>
              <site name="little_tip" pos="0.0235 0 0"/>
              <site name="little_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_6" pos="0.0165 0 -0.007"/>
              <site name="kapandji_7" pos="0 0 -0.007"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="index_distal" body2="index_middle"/>
    <exclude body1="index_middle" body2="index_proximal"/>
    <exclude body1="index_proximal" body2="palm"/>
    <exclude body1="little_distal" body2="little_middle"/>
    <exclude body1="little_middle" body2="little_proximal"/>
    <exclude body1="little_proximal" body2="palm"/>
    <exclude body1="middle_distal" body2="middle_middle"/>
    <exclude body1="middle_middle" body2="middle_proximal"/>
    <exclude body1="middle_proximal" body2="palm"/>
    <exclude body1="palm" body2="ring_proximal"/>
    <exclude body1="palm" body2="thumb_metacarpal"/>
    <exclude body1="ring_distal" body2="ring_middle"/>
    <exclude body1="ring_middle" body2="ring_proximal"/>
    <exclude body1="thumb_distal" body2="thumb_proximal"/>
    <exclude body1="thumb_metacarpal" body2="thumb_proximal"/>
  </contact>
  <equality>
    <joint name="index_dip_coupling" joint1="index_dip" joint2="index_pip" polycoef="0 0.6667 0 0 0" solref="0.002 1"/>
    <joint name="middle_dip_coupling" joint1="middle_dip" joint2="middle_pip" polycoef="0 0.6667 0 0 0" solref="0.002 1"/>
    <joint name="ring_dip_coupling" joint1="ring_dip" joint2="ring_pip" polycoef="0 0.6667 0 0 0" solref="0.002 1"/>
    <joint name="little_dip_coupling" joint1="little_dip" joint2="little_pip" polycoef="0 0.6667 0 0 0" solref="0.002 1"/>
  </equality>
</mujoco>
