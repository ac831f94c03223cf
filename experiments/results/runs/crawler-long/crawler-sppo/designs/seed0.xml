<mujoco model="sppo-crawler">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.01" integrator="Euler" iterations="4" ls_iterations="4"/>
  <default>
    <joint armature="1" damping="1"/>
    <geom contype="1" conaffinity="0" condim="3" density="5" friction="1 0.5 0.5" margin="0.01" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.1 0.15 0.2" width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="40 40" reflectance="0.1"/>
  </asset>
  <worldbody>
    <light directional="true" pos="0 0 10" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" pos="0 0 0" size="200 200 0.125" conaffinity="1" condim="3" material="grid"/>
    <body name="0" pos="0 0 0">
      <joint name="0_joint" type="free" armature="0" damping="0" limited="false"/>
      <geom name="0_geom" type="sphere" pos="0 0 0" size="0.25"/>
      <body name="1" pos="0 0 0">
        <joint name="1_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="1_geom" type="capsule" fromto="-0.00015155005719710314 -0.00017546315169190524 -0 0.3711619569674135 0.42972762902317496 0" size="0.083095902621201617"/>
        <body name="11" pos="0.3711619569674135 0.42972762902317496 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-0.00072228418745262364 -0.00067855216237269766 -0 0.37125008508820811 0.3487720656132669 0" size="0.079562581563051293"/>
          <body name="111" pos="0.37125008508820811 0.3487720656132669 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.00022815577843453557 -0.00027855389958917308 -0 0.34802482662730649 0.42490123754940545 0" size="0.078014111550936599"/>
          </body>
          <body name="211" pos="0.37125008508820811 0.3487720656132669 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-1.2918159733972461e-06 -1.3460121914858524e-06 -0 0.39981128383851616 0.41658477168772912 0" size="0.080568846276994288"/>
          </body>
        </body>
        <body name="21" pos="0.3711619569674135 0.42972762902317496 0">
          <joint name="21_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="21_geom" type="capsule" fromto="-1.1177036538143127e-05 -1.3170117265591092e-05 -0 0.37630301803639998 0.44340508846171978 0" size="0.08310188243269033"/>
          <body name="121" pos="0.37630301803639998 0.44340508846171978 0">
            <joint name="121_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="121_geom" type="capsule" fromto="-0.00044387787951552597 -0.00041211871251098587 -0 0.40798943613664074 0.37879806338228272 0" size="0.084513758877930056"/>
          </body>
          <body name="221" pos="0.37630301803639998 0.44340508846171978 0">
            <joint name="221_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="221_geom" type="capsule" fromto="-9.4863149998769973e-05 -9.2857238771827894e-05 -0 0.41608947737823476 0.40729113414278151 0" size="0.081095490248864671"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="0.00010264519955566998 -0.00011475712567765009 -0 -0.40938069027680574 0.45768678445229316 0" size="0.076734650468549478"/>
        <body name="12" pos="-0.40938069027680574 0.45768678445229316 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="0.00040048207310352201 -0.00049881553503925845 -0 -0.37797983502806165 0.47078814834949245 0" size="0.076224666714196698"/>
          <body name="112" pos="-0.37797983502806165 0.47078814834949245 0">
            <joint name="112_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="112_geom" type="capsule" fromto="0.00021233040127922894 -0.00022051695808102768 -0 -0.37257329068618827 0.38693813146574518 0" size="0.076365002973512508"/>
          </body>
          <body name="212" pos="-0.37797983502806165 0.47078814834949245 0">
            <joint name="212_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="212_geom" type="capsule" fromto="9.2034968701539753e-05 -7.8383840237104108e-05 -0 -0.4436823764869261 0.37787298681384851 0" size="0.077990059610651252"/>
          </body>
        </body>
        <body name="22" pos="-0.40938069027680574 0.45768678445229316 0">
          <joint name="22_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="22_geom" type="capsule" fromto="0.00020958901974827698 -0.00020289945508466403 -0 -0.44271674977488407 0.42858632286205922 0" size="0.082631332787472728"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="1.3636119915544599e-06 1.1101528071710623e-06 -0 -0.40901412918051905 -0.33298928617132667 0" size="0.079134788195043854"/>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-3.9239710391075095e-05 4.0234930747396752e-05 -0 0.37605390401975625 -0.3855916018423125 0" size="0.076519074146155303"/>
        <body name="14" pos="0.37605390401975625 -0.3855916018423125 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00045765668152954869 0.00047025679813183211 -0 0.38064602956758731 -0.39112590356553345 0" size="0.083110372693908613"/>
          <body name="114" pos="0.38064602956758731 -0.39112590356553345 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-1.4357569815851911e-06 1.6818284904444078e-06 -0 0.37428835424012785 -0.43843688442844259 0" size="0.079008501918392718"/>
          </body>
          <body name="214" pos="0.38064602956758731 -0.39112590356553345 0">
            <joint name="214_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="214_geom" type="capsule" fromto="-0.0002482082571379891 0.00026999467443492795 -0 0.38587412190455295 -0.41974412583125043 0" size="0.078173694102675606"/>
          </body>
        </body>
        <body name="24" pos="0.37605390401975625 -0.3855916018423125 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00022349068146980974 0.00028009564946158456 -0 0.30253633610320585 -0.3791617215951022 0" size="0.080370850134361432"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="168.68750930877789"/>
    <motor name="2_joint" joint="2_joint" gear="157.99955210212215"/>
    <motor name="3_joint" joint="3_joint" gear="206.97840244182356"/>
    <motor name="4_joint" joint="4_joint" gear="197.0636320264687"/>
    <motor name="11_joint" joint="11_joint" gear="133.48235246264466"/>
    <motor name="12_joint" joint="12_joint" gear="141.22465474381355"/>
    <motor name="14_joint" joint="14_joint" gear="126.87774446416537"/>
    <motor name="21_joint" joint="21_joint" gear="141.36263589491614"/>
    <motor name="22_joint" joint="22_joint" gear="117.09608055443962"/>
    <motor name="24_joint" joint="24_joint" gear="149.17683266962652"/>
    <motor name="111_joint" joint="111_joint" gear="160.29266804274968"/>
    <motor name="112_joint" joint="112_joint" gear="167.07157583304968"/>
    <motor name="114_joint" joint="114_joint" gear="137.34980277292851"/>
    <motor name="211_joint" joint="211_joint" gear="142.5154719609435"/>
    <motor name="212_joint" joint="212_joint" gear="183.14338873331016"/>
    <motor name="214_joint" joint="214_joint" gear="186.59508888044306"/>
    <motor name="121_joint" joint="121_joint" gear="170.65862362263056"/>
    <motor name="221_joint" joint="221_joint" gear="178.32283016241456"/>
  </actuator>
</mujoco>