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
        <geom name="1_geom" type="capsule" fromto="-5.4142162747039137e-05 -6.1184717475833766e-05 -0 0.36643585951664159 0.41410009131499126 0" size="0.081421542541093267"/>
        <body name="11" pos="0.36643585951664159 0.41410009131499126 0">
          <joint name="11_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="11_geom" type="capsule" fromto="-8.5780802334232373e-05 -9.1783737079726842e-05 -0 0.39588149572946119 0.42358525602483843 0" size="0.080668198689919896"/>
          <body name="111" pos="0.39588149572946119 0.42358525602483843 0">
            <joint name="111_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="111_geom" type="capsule" fromto="-0.0014114437320975747 -0.0014378813189233083 -0 0.40038032894379394 0.4078798058758546 0" size="0.077175972663064168"/>
          </body>
          <body name="211" pos="0.39588149572946119 0.42358525602483843 0">
            <joint name="211_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="211_geom" type="capsule" fromto="-0 -0 -0 0.39394200282033442 0.45112334360868367 0" size="0.080454069139300449"/>
          </body>
        </body>
      </body>
      <body name="2" pos="0 0 0">
        <joint name="2_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="2_geom" type="capsule" fromto="4.271908570067933e-06 -5.1144854021961806e-06 -0 -0.32884013986738586 0.39369945948565799 0" size="0.084156967117849119"/>
        <body name="12" pos="-0.32884013986738586 0.39369945948565799 0">
          <joint name="12_joint" type="hinge" pos="0 0 0" axis="-0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="12_geom" type="capsule" fromto="4.9142057176117368e-05 -4.5571106094449118e-05 -0 -0.43830922406677231 0.40645909634059563 0" size="0.078588175027082735"/>
        </body>
      </body>
      <body name="3" pos="0 0 0">
        <joint name="3_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="3_geom" type="capsule" fromto="8.9101379956070241e-05 8.606816232887692e-05 -0 -0.41530210019013308 -0.40116425348643225 0" size="0.082642056070682507"/>
        <body name="13" pos="-0.41530210019013308 -0.40116425348643225 0">
          <joint name="13_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 -0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="13_geom" type="capsule" fromto="0.00066406882786872309 0.00069281641417852889 -0 -0.39796388648888753 -0.41519177115220235 0" size="0.077206092475018417"/>
        </body>
      </body>
      <body name="4" pos="0 0 0">
        <joint name="4_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
        <geom name="4_geom" type="capsule" fromto="-0.00046388420297022458 0.00051458993298098292 -0 0.39930580685494399 -0.44295267455268794 0" size="0.081559333110481996"/>
        <body name="14" pos="0.39930580685494399 -0.44295267455268794 0">
          <joint name="14_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="14_geom" type="capsule" fromto="-0.00065806429073853338 0.00068070998383973282 -0 0.39512474959382282 -0.40872201348113685 0" size="0.083877615814234141"/>
          <body name="114" pos="0.39512474959382282 -0.40872201348113685 0">
            <joint name="114_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
            <geom name="114_geom" type="capsule" fromto="-0.00037110160699947053 0.00035608098477235653 -0 0.42991059485402916 -0.41250963372926253 0" size="0.073648233819247511"/>
          </body>
        </body>
        <body name="24" pos="0.39930580685494399 -0.44295267455268794 0">
          <joint name="24_joint" type="hinge" pos="0 0 0" axis="0.70710678118654757 0.70710678118654757 0" limited="true" range="-30 30"/>
          <geom name="24_geom" type="capsule" fromto="-0.00095588636048824329 0.0011654810459432487 -0 0.35838095561399586 -0.43696220414924325 0" size="0.083432685618534577"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="1_joint" joint="1_joint" gear="140.46820757550987"/>
    <motor name="2_joint" joint="2_joint" gear="96.448517253191838"/>
    <motor name="3_joint" joint="3_joint" gear="151.89822367968281"/>
    <motor name="4_joint" joint="4_joint" gear="130.864426311633"/>
    <motor name="11_joint" joint="11_joint" gear="162.61762310375209"/>
    <motor name="12_joint" joint="12_joint" gear="121.44077838980547"/>
    <motor name="13_joint" joint="13_joint" gear="96.99710791355065"/>
    <motor name="14_joint" joint="14_joint" gear="157.45076584585289"/>
    <motor name="24_joint" joint="24_joint" gear="144.91246717191893"/>
    <motor name="111_joint" joint="111_joint" gear="129.36416034784827"/>
    <motor name="211_joint" joint="211_joint" gear="104.6346618786054"/>
    <motor name="114_joint" joint="114_joint" gear="105.27970067098956"/>
  </actuator>
</mujoco>