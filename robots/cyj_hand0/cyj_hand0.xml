<!-- Generated from robots/cyj_hand0/hand.toml by `python -m cyjplan.tendons.generate`. Do not edit. -->
<mujoco model="cyj_hand0">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>
  <default>
    <default class="cyj_hand0">
      <joint damping="0.02" armature="0.0001"/>
      <geom friction="1 0.005 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>
      <site size="0.0015" rgba="0.9 0.2 0.2 1" group="4"/>
      <default class="cyj_tendon_site">
        <site size="0.0005" rgba="0.95 0.85 0.1 1" group="4"/>
      </default>
      <default class="cyj_motor">
        <tendon width="0.000275" rgba="0.85 0.15 0.10 1" group="3"/>
      </default>
      <default class="cyj_sma">
        <tendon width="0.000275" rgba="0.10 0.35 0.85 1" group="3"/>
      </default>
      <default class="cyj_spring">
        <tendon width="0.000275" rgba="0.15 0.65 0.25 1" group="3"/>
      </default>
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
      <site name="kapandji_10" pos="0.0733 -0.0291 -0.0125"/>
      <site name="index_lat_radial.index_mcp_abd.parent" class="cyj_tendon_site" pos="0.0836327795 0.030935384 -0.000529621915"/>
      <site name="middle_lat_radial.middle_mcp_abd.parent" class="cyj_tendon_site" pos="0.087 0.0125 0"/>
      <site name="ring_lat_ulnar.ring_mcp_abd.parent" class="cyj_tendon_site" pos="0.0827727626 -0.0151788316 -0.00159424089"/>
      <site name="little_lat_ulnar.little_mcp_abd.parent" class="cyj_tendon_site" pos="0.0737007116 -0.0330704994 -0.005"/>
      <site name="thumb_abd.thumb_cmc_abd.parent" class="cyj_tendon_site" pos="0.0200663996 0.0256550949 -0.0172248479"/>
      <site name="thumb_add.thumb_cmc_abd.parent" class="cyj_tendon_site" pos="0.0231041899 0.0225455363 -0.00799974762"/>
      <site name="index_abd_spring.index_mcp_abd.parent" class="cyj_tendon_site" pos="0.0844128841 0.0220187471 -0.00147037808"/>
      <site name="middle_abd_spring.middle_mcp_abd.parent" class="cyj_tendon_site" pos="0.087 0.0035 0"/>
      <site name="ring_abd_spring.ring_mcp_abd.parent" class="cyj_tendon_site" pos="0.0832436829 -0.00619313693 -0.00140575911"/>
      <site name="little_abd_spring.little_mcp_abd.parent" class="cyj_tendon_site" pos="0.0743285198 -0.0240924229 -0.005"/>
      <body name="thumb_abduction" pos="0.0243 0.03 -0.01" quat="0.856740727 -0.434604013 -0.158433929 0.228064395">
        <joint name="thumb_cmc_abd" axis="-0.59898944 0.0450992049 0.799485905" range="0 0.925024504"/>
        <inertial pos="0 0 0" mass="0.008" fullinertia="8e-08 8e-08 8e-08 0 0 0"/>
        <site name="thumb_flex_proximal.thumb_cmc_flex.parent" class="cyj_tendon_site" pos="-0.00243339063 0.000792436743 -0.00604288043"/>
        <site name="thumb_flex_middle.thumb_cmc_flex.parent" class="cyj_tendon_site" pos="0.00515452983 -0.000163552885 -0.00123148283"/>
        <site name="thumb_flex_distal.thumb_cmc_flex.parent" class="cyj_tendon_site" pos="0.00515452983 -0.000163552885 -0.00123148283"/>
        <site name="thumb_ext_proximal.thumb_cmc_flex.parent" class="cyj_tendon_site" pos="0.00515452983 -0.00508091762 0.00416384145"/>
        <site name="thumb_ext_middle.thumb_cmc_flex.parent" class="cyj_tendon_site" pos="0.00686181193 -0.00196500589 0.00159162803"/>
        <site name="thumb_abd.thumb_cmc_abd.child" class="cyj_tendon_site" pos="0.00640605539 0.00526194777 0.00450270586"/>
        <site name="thumb_add.thumb_cmc_abd.child" class="cyj_tendon_site" pos="0.00480454154 -0.00478965055 0.00386983568"/>
        <site name="thumb_cmc_spring.thumb_cmc_flex.parent" class="cyj_tendon_site" pos="0.00515452983 -0.00508091762 0.00416384145"/>
        <body name="thumb_flexion" pos="0.008 0 0" quat="1 0 0 0">
          <joint name="thumb_cmc_flex" axis="-0.316806899 0.701015265 0.638913913" range="0 1.8675023"/>
          <inertial pos="0 0 0" mass="0.008" fullinertia="8e-08 8e-08 8e-08 0 0 0"/>
          <site name="thumb_flex_proximal.thumb_cmc_flex.child" class="cyj_tendon_site" pos="0.00901065555 0.00568676387 -0.00177155392"/>
          <site name="thumb_flex_middle.thumb_cmc_flex.child" class="cyj_tendon_site" pos="0.00284547017 0.00124133146 4.89459989e-05"/>
          <site name="thumb_flex_distal.thumb_cmc_flex.child" class="cyj_tendon_site" pos="0.00284547017 0.00124133146 4.89459989e-05"/>
          <site name="thumb_ext_proximal.thumb_cmc_flex.child" class="cyj_tendon_site" pos="0.00284547017 -0.00367603328 0.00544427028"/>
          <site name="thumb_ext_middle.thumb_cmc_flex.child" class="cyj_tendon_site" pos="0.00113818807 -0.00140305215 0.00210379956"/>
          <site name="thumb_opp.thumb_cmc_rot.parent" class="cyj_tendon_site" pos="0.01 0.00787909954 0.00345250495"/>
          <site name="thumb_cmc_spring.thumb_cmc_flex.child" class="cyj_tendon_site" pos="0.00284547017 -0.00367603328 0.00544427028"/>
          <site name="thumb_rot_spring.thumb_cmc_rot.parent" class="cyj_tendon_site" pos="0.01 -0.0012225423 0.00771397371"/>
          <body name="thumb_metacarpal" pos="0.006 0 0" quat="0.964095404 -0.265556117 0 0">
            <joint name="thumb_cmc_rot" axis="1 0 0" range="-0.698131701 0.645771823"/>
            <inertial pos="0.022 0 0" mass="0.024" fullinertia="1.06032e-06 6.53624e-06 6.53624e-06 0 0 0"/>
            <geom name="thumb_metacarpal_collision" type="capsule" fromto="0.004 0 0 0.04 0 0" size="0.0094" rgba="0.80 0.66 0.52 1"/>
            <site name="thumb_metacarpal_pad" pos="0.022 0 -0.0094"/>
            <site name="thumb_flex_middle.thumb_cmc_rot.axis" class="cyj_tendon_site" pos="0 0 0"/>
            <site name="thumb_flex_middle.thumb_mcp.parent" class="cyj_tendon_site" pos="0.033 0 -0.005"/>
            <site name="thumb_flex_distal.thumb_cmc_rot.axis" class="cyj_tendon_site" pos="0 0 0"/>
            <site name="thumb_flex_distal.thumb_mcp.parent" class="cyj_tendon_site" pos="0.042 0 -0.0006"/>
            <site name="thumb_ext_middle.thumb_cmc_rot.axis" class="cyj_tendon_site" pos="0 0 0"/>
            <site name="thumb_ext_middle.thumb_mcp.parent" class="cyj_tendon_site" pos="0.0395 0 0.0065"/>
            <site name="thumb_opp.thumb_cmc_rot.child" class="cyj_tendon_site" pos="0.004 0.005 -0.007"/>
            <site name="thumb_mcp_spring.thumb_mcp.parent" class="cyj_tendon_site" pos="0.0395 0 0.0065"/>
            <site name="thumb_rot_spring.thumb_cmc_rot.child" class="cyj_tendon_site" pos="0.004 -0.005 -0.006"/>
            <body name="thumb_proximal" pos="0.044 0 0" quat="1 0 0 0">
              <joint name="thumb_mcp" axis="0 1 0" range="0 1.30899694"/>
              <inertial pos="0.0158 0 0" mass="0.014" fullinertia="4.48e-07 2.86738667e-06 2.86738667e-06 0 0 0"/>
              <geom name="thumb_proximal_collision" type="capsule" fromto="0 0 0 0.0316 0 0" size="0.008" rgba="0.80 0.66 0.52 1"/>
              <site name="thumb_proximal_pad" pos="0.0158 0 -0.008"/>
              <site name="thumb_flex_middle.thumb_mcp.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
              <site name="thumb_flex_distal.thumb_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
              <site name="thumb_flex_distal.thumb_ip.parent" class="cyj_tendon_site" pos="0.0228 0 -0.004"/>
              <site name="thumb_ext_middle.thumb_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
              <site name="thumb_mcp_spring.thumb_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
              <site name="thumb_ip_spring.thumb_ip.parent" class="cyj_tendon_site" pos="0.0292 0 0.0052"/>
              <body name="thumb_distal" pos="0.0316 0 0" quat="1 0 0 0">
                <joint name="thumb_ip" axis="0 1 0" range="0 1.57079633"/>
                <inertial pos="0.00905 0 0" mass="0.01" fullinertia="2.8125e-07 1.05363333e-06 1.05363333e-06 0 0 0"/>
                <geom name="thumb_distal_collision" type="capsule" fromto="0 0 0 0.0181 0 0" size="0.0075" rgba="0.80 0.66 0.52 1"/>
                <site name="thumb_tip" pos="0.0256 0 0"/>
                <site name="thumb_distal_pad" pos="0.0181 0 -0.0075"/>
                <site name="thumb_flex_distal.thumb_ip.child" class="cyj_tendon_site" pos="0.0076 0 -0.004112"/>
                <site name="thumb_ip_spring.thumb_ip.child" class="cyj_tendon_site" pos="0.0024 0 0.0052"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="index_knuckle" pos="0.09 0.027 -0.001" quat="0.997679061 0.052286144 0.00228286235 0.0435596085">
        <joint name="index_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <site name="index_flex_proximal.index_mcp.parent" class="cyj_tendon_site" pos="-0.011 0 -0.005"/>
        <site name="index_flex_middle.index_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="index_flex_distal.index_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="index_ext_proximal.index_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="index_ext_middle.index_mcp.parent" class="cyj_tendon_site" pos="-0.0015 0 0.0022"/>
        <site name="index_lat_radial.index_mcp_abd.child" class="cyj_tendon_site" pos="0.006 0.0045 0"/>
        <site name="index_mcp_spring.index_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="index_abd_spring.index_mcp_abd.child" class="cyj_tendon_site" pos="0.006 -0.0045 0"/>
        <body name="index_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="index_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.0235 0 0" mass="0.016" fullinertia="5.78e-07 5.75033333e-06 5.75033333e-06 0 0 0"/>
          <geom name="index_proximal_collision" type="capsule" fromto="0 0 0 0.047 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="index_proximal_pad" pos="0.0235 0 -0.0085"/>
          <site name="index_proximal_radial" pos="0.0235 0.0085 0"/>
          <site name="kapandji_1" pos="0.0235 0.0085 0"/>
          <site name="index_flex_proximal.index_mcp.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
          <site name="index_flex_middle.index_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="index_flex_middle.index_pip.parent" class="cyj_tendon_site" pos="0.036 0 -0.005"/>
          <site name="index_flex_distal.index_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="index_flex_distal.index_pip.parent" class="cyj_tendon_site" pos="0.044 0 -0.0008"/>
          <site name="index_ext_proximal.index_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="index_ext_middle.index_mcp.child" class="cyj_tendon_site" pos="0.0015 0 0.0022"/>
          <site name="index_ext_middle.index_pip.parent" class="cyj_tendon_site" pos="0.044 0 0.0065"/>
          <site name="index_mcp_spring.index_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="index_pip_spring.index_pip.parent" class="cyj_tendon_site" pos="0.044 0 0.0065"/>
          <body name="index_middle" pos="0.047 0 0" quat="1 0 0 0">
            <joint name="index_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="index_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="index_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="index_middle_radial" pos="0.0145 0.00775 0"/>
            <site name="kapandji_2" pos="0.0145 0.00775 0"/>
            <site name="index_flex_middle.index_pip.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
            <site name="index_flex_distal.index_pip.child" class="cyj_tendon_site" pos="0.003 0 -0.0008"/>
            <site name="index_flex_distal.index_dip.parent" class="cyj_tendon_site" pos="0.02185 0 -0.00325"/>
            <site name="index_ext_middle.index_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="index_pip_spring.index_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="index_dip_spring.index_dip.parent" class="cyj_tendon_site" pos="0.0266 0 0.0052"/>
            <body name="index_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="index_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="index_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="index_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="index_distal_radial" pos="0.01175 0.007 0"/>
              <site name="index_tip" pos="0.0235 0 0"/>
              <site name="index_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_3" pos="0.0165 0 -0.007"/>
              <site name="index_flex_distal.index_dip.child" class="cyj_tendon_site" pos="0.006175 0 -0.003341"/>
              <site name="index_dip_spring.index_dip.child" class="cyj_tendon_site" pos="0.0024 0 0.0052"/>
            </body>
          </body>
        </body>
      </body>
      <body name="middle_knuckle" pos="0.093 0.008 0" quat="1 0 0 0">
        <joint name="middle_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <site name="middle_flex_proximal.middle_mcp.parent" class="cyj_tendon_site" pos="-0.011 0 -0.005"/>
        <site name="middle_flex_middle.middle_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="middle_flex_distal.middle_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="middle_ext_proximal.middle_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="middle_ext_middle.middle_mcp.parent" class="cyj_tendon_site" pos="-0.0015 0 0.0022"/>
        <site name="middle_lat_radial.middle_mcp_abd.child" class="cyj_tendon_site" pos="0.006 0.0045 0"/>
        <site name="middle_mcp_spring.middle_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="middle_abd_spring.middle_mcp_abd.child" class="cyj_tendon_site" pos="0.006 -0.0045 0"/>
        <body name="middle_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="middle_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.0235 0 0" mass="0.016" fullinertia="5.78e-07 5.75033333e-06 5.75033333e-06 0 0 0"/>
          <geom name="middle_proximal_collision" type="capsule" fromto="0 0 0 0.047 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="middle_proximal_pad" pos="0.0235 0 -0.0085"/>
          <site name="middle_proximal_radial" pos="0.0235 0.0085 0"/>
          <site name="middle_flex_proximal.middle_mcp.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
          <site name="middle_flex_middle.middle_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="middle_flex_middle.middle_pip.parent" class="cyj_tendon_site" pos="0.036 0 -0.005"/>
          <site name="middle_flex_distal.middle_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="middle_flex_distal.middle_pip.parent" class="cyj_tendon_site" pos="0.044 0 -0.0008"/>
          <site name="middle_ext_proximal.middle_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="middle_ext_middle.middle_mcp.child" class="cyj_tendon_site" pos="0.0015 0 0.0022"/>
          <site name="middle_ext_middle.middle_pip.parent" class="cyj_tendon_site" pos="0.044 0 0.0065"/>
          <site name="middle_mcp_spring.middle_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="middle_pip_spring.middle_pip.parent" class="cyj_tendon_site" pos="0.044 0 0.0065"/>
          <body name="middle_middle" pos="0.047 0 0" quat="1 0 0 0">
            <joint name="middle_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="middle_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="middle_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="middle_middle_radial" pos="0.0145 0.00775 0"/>
            <site name="middle_flex_middle.middle_pip.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
            <site name="middle_flex_distal.middle_pip.child" class="cyj_tendon_site" pos="0.003 0 -0.0008"/>
            <site name="middle_flex_distal.middle_dip.parent" class="cyj_tendon_site" pos="0.02185 0 -0.00325"/>
            <site name="middle_ext_middle.middle_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="middle_pip_spring.middle_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="middle_dip_spring.middle_dip.parent" class="cyj_tendon_site" pos="0.0266 0 0.0052"/>
            <body name="middle_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="middle_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="middle_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="middle_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="middle_distal_radial" pos="0.01175 0.007 0"/>
              <site name="middle_tip" pos="0.0235 0 0"/>
              <site name="middle_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_4" pos="0.0165 0 -0.007"/>
              <site name="middle_flex_distal.middle_dip.child" class="cyj_tendon_site" pos="0.006175 0 -0.003341"/>
              <site name="middle_dip_spring.middle_dip.child" class="cyj_tendon_site" pos="0.0024 0 0.0052"/>
            </body>
          </body>
        </body>
      </body>
      <body name="ring_knuckle" pos="0.089 -0.011 -0.0015" quat="0.999602513 0.0104681957 -0.000274119352 -0.026175513">
        <joint name="ring_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <site name="ring_flex_proximal.ring_mcp.parent" class="cyj_tendon_site" pos="-0.011 0 -0.005"/>
        <site name="ring_flex_middle.ring_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="ring_flex_distal.ring_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="ring_ext_proximal.ring_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="ring_ext_middle.ring_mcp.parent" class="cyj_tendon_site" pos="-0.0015 0 0.0022"/>
        <site name="ring_lat_ulnar.ring_mcp_abd.child" class="cyj_tendon_site" pos="0.006 -0.0045 0"/>
        <site name="ring_mcp_spring.ring_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="ring_abd_spring.ring_mcp_abd.child" class="cyj_tendon_site" pos="0.006 0.0045 0"/>
        <body name="ring_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="ring_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.0235 0 0" mass="0.016" fullinertia="5.78e-07 5.75033333e-06 5.75033333e-06 0 0 0"/>
          <geom name="ring_proximal_collision" type="capsule" fromto="0 0 0 0.047 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="ring_proximal_pad" pos="0.0235 0 -0.0085"/>
          <site name="ring_proximal_radial" pos="0.0235 0.0085 0"/>
          <site name="ring_flex_proximal.ring_mcp.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
          <site name="ring_flex_middle.ring_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="ring_flex_middle.ring_pip.parent" class="cyj_tendon_site" pos="0.036 0 -0.005"/>
          <site name="ring_flex_distal.ring_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="ring_flex_distal.ring_pip.parent" class="cyj_tendon_site" pos="0.044 0 -0.0008"/>
          <site name="ring_ext_proximal.ring_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="ring_ext_middle.ring_mcp.child" class="cyj_tendon_site" pos="0.0015 0 0.0022"/>
          <site name="ring_ext_middle.ring_pip.parent" class="cyj_tendon_site" pos="0.044 0 0.0065"/>
          <site name="ring_mcp_spring.ring_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="ring_pip_spring.ring_pip.parent" class="cyj_tendon_site" pos="0.044 0 0.0065"/>
          <body name="ring_middle" pos="0.047 0 0" quat="1 0 0 0">
            <joint name="ring_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="ring_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="ring_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="ring_middle_radial" pos="0.0145 0.00775 0"/>
            <site name="ring_flex_middle.ring_pip.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
            <site name="ring_flex_distal.ring_pip.child" class="cyj_tendon_site" pos="0.003 0 -0.0008"/>
            <site name="ring_flex_distal.ring_dip.parent" class="cyj_tendon_site" pos="0.02185 0 -0.00325"/>
            <site name="ring_ext_middle.ring_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="ring_pip_spring.ring_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="ring_dip_spring.ring_dip.parent" class="cyj_tendon_site" pos="0.0266 0 0.0052"/>
            <body name="ring_distal" pos="0.029 0 0" quat="1 0 0 0">
              <joint name="ring_dip" axis="0 1 0" range="0 1.57079633"/>
              <inertial pos="0.00825 0 0" mass="0.007" fullinertia="1.715e-07 6.28395833e-07 6.28395833e-07 0 0 0"/>
              <geom name="ring_distal_collision" type="capsule" fromto="0 0 0 0.0165 0 0" size="0.007" rgba="0.78 0.79 0.82 1"/>
              <site name="ring_distal_pad" pos="0.01175 0 -0.007"/>
              <site name="ring_distal_radial" pos="0.01175 0.007 0"/>
              <site name="ring_tip" pos="0.0235 0 0"/>
              <site name="ring_tip_pad" pos="0.0165 0 -0.007"/>
              <site name="kapandji_5" pos="0.0165 0 -0.007"/>
              <site name="ring_flex_distal.ring_dip.child" class="cyj_tendon_site" pos="0.006175 0 -0.003341"/>
              <site name="ring_dip_spring.ring_dip.child" class="cyj_tendon_site" pos="0.0024 0 0.0052"/>
            </body>
          </body>
        </body>
      </body>
      <body name="little_knuckle" pos="0.08 -0.029 -0.005" quat="0.999390827 0 0 -0.0348994967">
        <joint name="little_mcp_abd" axis="0 0 1" range="-0.261799388 0.261799388"/>
        <inertial pos="0 0 0" mass="0.004" fullinertia="4e-08 4e-08 4e-08 0 0 0"/>
        <site name="little_flex_proximal.little_mcp.parent" class="cyj_tendon_site" pos="-0.011 0 -0.005"/>
        <site name="little_flex_middle.little_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="little_flex_distal.little_mcp.parent" class="cyj_tendon_site" pos="-0.002 0 -0.0006"/>
        <site name="little_ext_proximal.little_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="little_ext_middle.little_mcp.parent" class="cyj_tendon_site" pos="-0.0015 0 0.0022"/>
        <site name="little_lat_ulnar.little_mcp_abd.child" class="cyj_tendon_site" pos="0.006 -0.0045 0"/>
        <site name="little_mcp_spring.little_mcp.parent" class="cyj_tendon_site" pos="-0.0045 0 0.0065"/>
        <site name="little_abd_spring.little_mcp_abd.child" class="cyj_tendon_site" pos="0.006 0.0045 0"/>
        <body name="little_proximal" pos="0 0 0" quat="1 0 0 0">
          <joint name="little_mcp" axis="0 1 0" range="0 1.57079633"/>
          <inertial pos="0.019 0 0" mass="0.013" fullinertia="4.69625e-07 3.51189583e-06 3.51189583e-06 0 0 0"/>
          <geom name="little_proximal_collision" type="capsule" fromto="0 0 0 0.038 0 0" size="0.0085" rgba="0.78 0.79 0.82 1"/>
          <site name="little_proximal_pad" pos="0.019 0 -0.0085"/>
          <site name="little_proximal_radial" pos="0.019 0.0085 0"/>
          <site name="kapandji_9" pos="0.0057 0 -0.0085"/>
          <site name="little_flex_proximal.little_mcp.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
          <site name="little_flex_middle.little_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="little_flex_middle.little_pip.parent" class="cyj_tendon_site" pos="0.027 0 -0.005"/>
          <site name="little_flex_distal.little_mcp.child" class="cyj_tendon_site" pos="0.002 0 -0.0006"/>
          <site name="little_flex_distal.little_pip.parent" class="cyj_tendon_site" pos="0.035 0 -0.0008"/>
          <site name="little_ext_proximal.little_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="little_ext_middle.little_mcp.child" class="cyj_tendon_site" pos="0.0015 0 0.0022"/>
          <site name="little_ext_middle.little_pip.parent" class="cyj_tendon_site" pos="0.035 0 0.0065"/>
          <site name="little_mcp_spring.little_mcp.child" class="cyj_tendon_site" pos="0.0045 0 0.0065"/>
          <site name="little_pip_spring.little_pip.parent" class="cyj_tendon_site" pos="0.035 0 0.0065"/>
          <body name="little_middle" pos="0.038 0 0" quat="1 0 0 0">
            <joint name="little_pip" axis="0 1 0" range="0 1.91986218"/>
            <inertial pos="0.0145 0 0" mass="0.01" fullinertia="3.003125e-07 1.80036458e-06 1.80036458e-06 0 0 0"/>
            <geom name="little_middle_collision" type="capsule" fromto="0 0 0 0.029 0 0" size="0.00775" rgba="0.78 0.79 0.82 1"/>
            <site name="little_middle_pad" pos="0.0145 0 -0.00775"/>
            <site name="little_middle_radial" pos="0.0145 0.00775 0"/>
            <site name="kapandji_8" pos="0 0 -0.00775"/>
            <site name="little_flex_middle.little_pip.child" class="cyj_tendon_site" pos="0.0095 0 -0.00514"/>
            <site name="little_flex_distal.little_pip.child" class="cyj_tendon_site" pos="0.003 0 -0.0008"/>
            <site name="little_flex_distal.little_dip.parent" class="cyj_tendon_site" pos="0.02185 0 -0.00325"/>
            <site name="little_ext_middle.little_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="little_pip_spring.little_pip.child" class="cyj_tendon_site" pos="0.003 0 0.0065"/>
            <site name="little_dip_spring.little_dip.parent" class="cyj_tendon_site" pos="0.0266 0 0.0052"/>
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
              <site name="little_flex_distal.little_dip.child" class="cyj_tendon_site" pos="0.006175 0 -0.003341"/>
              <site name="little_dip_spring.little_dip.child" class="cyj_tendon_site" pos="0.0024 0 0.0052"/>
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
  <tendon>
    <spatial name="thumb_flex_proximal" class="cyj_motor">
      <site site="thumb_flex_proximal.thumb_cmc_flex.parent"/>
      <site site="thumb_flex_proximal.thumb_cmc_flex.child"/>
    </spatial>
    <spatial name="thumb_flex_middle" class="cyj_motor">
      <site site="thumb_flex_middle.thumb_cmc_flex.parent"/>
      <site site="thumb_flex_middle.thumb_cmc_flex.child"/>
      <site site="thumb_flex_middle.thumb_cmc_rot.axis"/>
      <site site="thumb_flex_middle.thumb_mcp.parent"/>
      <site site="thumb_flex_middle.thumb_mcp.child"/>
    </spatial>
    <spatial name="thumb_flex_distal" class="cyj_motor">
      <site site="thumb_flex_distal.thumb_cmc_flex.parent"/>
      <site site="thumb_flex_distal.thumb_cmc_flex.child"/>
      <site site="thumb_flex_distal.thumb_cmc_rot.axis"/>
      <site site="thumb_flex_distal.thumb_mcp.parent"/>
      <site site="thumb_flex_distal.thumb_mcp.child"/>
      <site site="thumb_flex_distal.thumb_ip.parent"/>
      <site site="thumb_flex_distal.thumb_ip.child"/>
    </spatial>
    <spatial name="index_flex_proximal" class="cyj_motor">
      <site site="index_flex_proximal.index_mcp.parent"/>
      <site site="index_flex_proximal.index_mcp.child"/>
    </spatial>
    <spatial name="index_flex_middle" class="cyj_motor">
      <site site="index_flex_middle.index_mcp.parent"/>
      <site site="index_flex_middle.index_mcp.child"/>
      <site site="index_flex_middle.index_pip.parent"/>
      <site site="index_flex_middle.index_pip.child"/>
    </spatial>
    <spatial name="index_flex_distal" class="cyj_motor">
      <site site="index_flex_distal.index_mcp.parent"/>
      <site site="index_flex_distal.index_mcp.child"/>
      <site site="index_flex_distal.index_pip.parent"/>
      <site site="index_flex_distal.index_pip.child"/>
      <site site="index_flex_distal.index_dip.parent"/>
      <site site="index_flex_distal.index_dip.child"/>
    </spatial>
    <spatial name="middle_flex_proximal" class="cyj_motor">
      <site site="middle_flex_proximal.middle_mcp.parent"/>
      <site site="middle_flex_proximal.middle_mcp.child"/>
    </spatial>
    <spatial name="middle_flex_middle" class="cyj_motor">
      <site site="middle_flex_middle.middle_mcp.parent"/>
      <site site="middle_flex_middle.middle_mcp.child"/>
      <site site="middle_flex_middle.middle_pip.parent"/>
      <site site="middle_flex_middle.middle_pip.child"/>
    </spatial>
    <spatial name="middle_flex_distal" class="cyj_motor">
      <site site="middle_flex_distal.middle_mcp.parent"/>
      <site site="middle_flex_distal.middle_mcp.child"/>
      <site site="middle_flex_distal.middle_pip.parent"/>
      <site site="middle_flex_distal.middle_pip.child"/>
      <site site="middle_flex_distal.middle_dip.parent"/>
      <site site="middle_flex_distal.middle_dip.child"/>
    </spatial>
    <spatial name="ring_flex_proximal" class="cyj_motor">
      <site site="ring_flex_proximal.ring_mcp.parent"/>
      <site site="ring_flex_proximal.ring_mcp.child"/>
    </spatial>
    <spatial name="ring_flex_middle" class="cyj_motor">
      <site site="ring_flex_middle.ring_mcp.parent"/>
      <site site="ring_flex_middle.ring_mcp.child"/>
      <site site="ring_flex_middle.ring_pip.parent"/>
      <site site="ring_flex_middle.ring_pip.child"/>
    </spatial>
    <spatial name="ring_flex_distal" class="cyj_motor">
      <site site="ring_flex_distal.ring_mcp.parent"/>
      <site site="ring_flex_distal.ring_mcp.child"/>
      <site site="ring_flex_distal.ring_pip.parent"/>
      <site site="ring_flex_distal.ring_pip.child"/>
      <site site="ring_flex_distal.ring_dip.parent"/>
      <site site="ring_flex_distal.ring_dip.child"/>
    </spatial>
    <spatial name="little_flex_proximal" class="cyj_motor">
      <site site="little_flex_proximal.little_mcp.parent"/>
      <site site="little_flex_proximal.little_mcp.child"/>
    </spatial>
    <spatial name="little_flex_middle" class="cyj_motor">
      <site site="little_flex_middle.little_mcp.parent"/>
      <site site="little_flex_middle.little_mcp.child"/>
      <site site="little_flex_middle.little_pip.parent"/>
      <site site="little_flex_middle.little_pip.child"/>
    </spatial>
    <spatial name="little_flex_distal" class="cyj_motor">
      <site site="little_flex_distal.little_mcp.parent"/>
      <site site="little_flex_distal.little_mcp.child"/>
      <site site="little_flex_distal.little_pip.parent"/>
      <site site="little_flex_distal.little_pip.child"/>
      <site site="little_flex_distal.little_dip.parent"/>
      <site site="little_flex_distal.little_dip.child"/>
    </spatial>
    <spatial name="thumb_ext_proximal" class="cyj_sma">
      <site site="thumb_ext_proximal.thumb_cmc_flex.parent"/>
      <site site="thumb_ext_proximal.thumb_cmc_flex.child"/>
    </spatial>
    <spatial name="thumb_ext_middle" class="cyj_sma">
      <site site="thumb_ext_middle.thumb_cmc_flex.parent"/>
      <site site="thumb_ext_middle.thumb_cmc_flex.child"/>
      <site site="thumb_ext_middle.thumb_cmc_rot.axis"/>
      <site site="thumb_ext_middle.thumb_mcp.parent"/>
      <site site="thumb_ext_middle.thumb_mcp.child"/>
    </spatial>
    <spatial name="index_ext_proximal" class="cyj_sma">
      <site site="index_ext_proximal.index_mcp.parent"/>
      <site site="index_ext_proximal.index_mcp.child"/>
    </spatial>
    <spatial name="index_ext_middle" class="cyj_sma">
      <site site="index_ext_middle.index_mcp.parent"/>
      <site site="index_ext_middle.index_mcp.child"/>
      <site site="index_ext_middle.index_pip.parent"/>
      <site site="index_ext_middle.index_pip.child"/>
    </spatial>
    <spatial name="middle_ext_proximal" class="cyj_sma">
      <site site="middle_ext_proximal.middle_mcp.parent"/>
      <site site="middle_ext_proximal.middle_mcp.child"/>
    </spatial>
    <spatial name="middle_ext_middle" class="cyj_sma">
      <site site="middle_ext_middle.middle_mcp.parent"/>
      <site site="middle_ext_middle.middle_mcp.child"/>
      <site site="middle_ext_middle.middle_pip.parent"/>
      <site site="middle_ext_middle.middle_pip.child"/>
    </spatial>
    <spatial name="ring_ext_proximal" class="cyj_sma">
      <site site="ring_ext_proximal.ring_mcp.parent"/>
      <site site="ring_ext_proximal.ring_mcp.child"/>
    </spatial>
    <spatial name="ring_ext_middle" class="cyj_sma">
      <site site="ring_ext_middle.ring_mcp.parent"/>
      <site site="ring_ext_middle.ring_mcp.child"/>
      <site site="ring_ext_middle.ring_pip.parent"/>
      <site site="ring_ext_middle.ring_pip.child"/>
    </spatial>
    <spatial name="little_ext_proximal" class="cyj_sma">
      <site site="little_ext_proximal.little_mcp.parent"/>
      <site site="little_ext_proximal.little_mcp.child"/>
    </spatial>
    <spatial name="little_ext_middle" class="cyj_sma">
      <site site="little_ext_middle.little_mcp.parent"/>
      <site site="little_ext_middle.little_mcp.child"/>
      <site site="little_ext_middle.little_pip.parent"/>
      <site site="little_ext_middle.little_pip.child"/>
    </spatial>
    <spatial name="index_lat_radial" class="cyj_sma">
      <site site="index_lat_radial.index_mcp_abd.parent"/>
      <site site="index_lat_radial.index_mcp_abd.child"/>
    </spatial>
    <spatial name="middle_lat_radial" class="cyj_sma">
      <site site="middle_lat_radial.middle_mcp_abd.parent"/>
      <site site="middle_lat_radial.middle_mcp_abd.child"/>
    </spatial>
    <spatial name="ring_lat_ulnar" class="cyj_sma">
      <site site="ring_lat_ulnar.ring_mcp_abd.parent"/>
      <site site="ring_lat_ulnar.ring_mcp_abd.child"/>
    </spatial>
    <spatial name="little_lat_ulnar" class="cyj_sma">
      <site site="little_lat_ulnar.little_mcp_abd.parent"/>
      <site site="little_lat_ulnar.little_mcp_abd.child"/>
    </spatial>
    <spatial name="thumb_abd" class="cyj_sma">
      <site site="thumb_abd.thumb_cmc_abd.parent"/>
      <site site="thumb_abd.thumb_cmc_abd.child"/>
    </spatial>
    <spatial name="thumb_add" class="cyj_sma">
      <site site="thumb_add.thumb_cmc_abd.parent"/>
      <site site="thumb_add.thumb_cmc_abd.child"/>
    </spatial>
    <spatial name="thumb_opp" class="cyj_sma">
      <site site="thumb_opp.thumb_cmc_rot.parent"/>
      <site site="thumb_opp.thumb_cmc_rot.child"/>
    </spatial>
    <spatial name="thumb_cmc_spring" class="cyj_spring" stiffness="150" springlength="-0.000666666667">
      <site site="thumb_cmc_spring.thumb_cmc_flex.parent"/>
      <site site="thumb_cmc_spring.thumb_cmc_flex.child"/>
    </spatial>
    <spatial name="thumb_mcp_spring" class="cyj_spring" stiffness="150" springlength="0.00233333333">
      <site site="thumb_mcp_spring.thumb_mcp.parent"/>
      <site site="thumb_mcp_spring.thumb_mcp.child"/>
    </spatial>
    <spatial name="thumb_ip_spring" class="cyj_spring" stiffness="250" springlength="-0.0012">
      <site site="thumb_ip_spring.thumb_ip.parent"/>
      <site site="thumb_ip_spring.thumb_ip.child"/>
    </spatial>
    <spatial name="thumb_rot_spring" class="cyj_spring" stiffness="200" springlength="0.002">
      <site site="thumb_rot_spring.thumb_cmc_rot.parent"/>
      <site site="thumb_rot_spring.thumb_cmc_rot.child"/>
    </spatial>
    <spatial name="index_mcp_spring" class="cyj_spring" stiffness="150" springlength="0.00233333333">
      <site site="index_mcp_spring.index_mcp.parent"/>
      <site site="index_mcp_spring.index_mcp.child"/>
    </spatial>
    <spatial name="index_pip_spring" class="cyj_spring" stiffness="150" springlength="-0.000666666667">
      <site site="index_pip_spring.index_pip.parent"/>
      <site site="index_pip_spring.index_pip.child"/>
    </spatial>
    <spatial name="index_dip_spring" class="cyj_spring" stiffness="250" springlength="-0.0012">
      <site site="index_dip_spring.index_dip.parent"/>
      <site site="index_dip_spring.index_dip.child"/>
    </spatial>
    <spatial name="index_abd_spring" class="cyj_spring" stiffness="200" springlength="0.002">
      <site site="index_abd_spring.index_mcp_abd.parent"/>
      <site site="index_abd_spring.index_mcp_abd.child"/>
    </spatial>
    <spatial name="middle_mcp_spring" class="cyj_spring" stiffness="150" springlength="0.00233333333">
      <site site="middle_mcp_spring.middle_mcp.parent"/>
      <site site="middle_mcp_spring.middle_mcp.child"/>
    </spatial>
    <spatial name="middle_pip_spring" class="cyj_spring" stiffness="150" springlength="-0.000666666667">
      <site site="middle_pip_spring.middle_pip.parent"/>
      <site site="middle_pip_spring.middle_pip.child"/>
    </spatial>
    <spatial name="middle_dip_spring" class="cyj_spring" stiffness="250" springlength="-0.0012">
      <site site="middle_dip_spring.middle_dip.parent"/>
      <site site="middle_dip_spring.middle_dip.child"/>
    </spatial>
    <spatial name="middle_abd_spring" class="cyj_spring" stiffness="200" springlength="0.002">
      <site site="middle_abd_spring.middle_mcp_abd.parent"/>
      <site site="middle_abd_spring.middle_mcp_abd.child"/>
    </spatial>
    <spatial name="ring_mcp_spring" class="cyj_spring" stiffness="150" springlength="0.00233333333">
      <site site="ring_mcp_spring.ring_mcp.parent"/>
      <site site="ring_mcp_spring.ring_mcp.child"/>
    </spatial>
    <spatial name="ring_pip_spring" class="cyj_spring" stiffness="150" springlength="-0.000666666667">
      <site site="ring_pip_spring.ring_pip.parent"/>
      <site site="ring_pip_spring.ring_pip.child"/>
    </spatial>
    <spatial name="ring_dip_spring" class="cyj_spring" stiffness="250" springlength="-0.0012">
      <site site="ring_dip_spring.ring_dip.parent"/>
      <site site="ring_dip_spring.ring_dip.child"/>
    </spatial>
    <spatial name="ring_abd_spring" class="cyj_spring" stiffness="200" springlength="0.002">
      <site site="ring_abd_spring.ring_mcp_abd.parent"/>
      <site site="ring_abd_spring.ring_mcp_abd.child"/>
    </spatial>
    <spatial name="little_mcp_spring" class="cyj_spring" stiffness="150" springlength="0.00233333333">
      <site site="little_mcp_spring.little_mcp.parent"/>
      <site site="little_mcp_spring.little_mcp.child"/>
    </spatial>
    <spatial name="little_pip_spring" class="cyj_spring" stiffness="150" springlength="-0.000666666667">
      <site site="little_pip_spring.little_pip.parent"/>
      <site site="little_pip_spring.little_pip.child"/>
    </spatial>
    <spatial name="little_dip_spring" class="cyj_spring" stiffness="250" springlength="-0.0012">
      <site site="little_dip_spring.little_dip.parent"/>
      <site site="little_dip_spring.little_dip.child"/>
    </spatial>
    <spatial name="little_abd_spring" class="cyj_spring" stiffness="200" springlength="0.002">
      <site site="little_abd_spring.little_mcp_abd.parent"/>
      <site site="little_abd_spring.little_mcp_abd.child"/>
    </spatial>
  </tendon>
</mujoco>
